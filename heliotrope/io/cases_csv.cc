#include "heliotrope/io/cases_csv.h"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "heliotrope/fault/fault.h"
#include "heliotrope/fault/fdir.h"
#include "heliotrope/io/format.h"

namespace heliotrope::io {

namespace {

// An optional number: nothing when there is none.
Cell Optional(const std::optional<double>& value) { return value ? Cell(*value) : Cell(); }

using C = campaign::CaseRecord;
constexpr CellKind kInteger = CellKind::kInteger, kSeed = CellKind::kSeed, kFlag = CellKind::kFlag,
                   kReal = CellKind::kReal, kText = CellKind::kText;

// cases.csv's columns, in kCasesHeader's order (a test checks the two agree).
constexpr Column<C> kCaseColumns[] = {
    {"case", kInteger, [](const C& c) { return Cell(c.case_index); }},
    {"seed", kSeed, [](const C& c) { return Cell(c.campaign_seed); }},
    {"success", kFlag, [](const C& c) { return Cell(c.success); }},
    {"acquisition_time_s", kReal, [](const C& c) { return Optional(c.acquisition_time_s); }},
    {"fuel_kg", kReal, [](const C& c) { return Cell(c.fuel_kg); }},
    {"pulses", kInteger, [](const C& c) { return Cell(c.pulses); }},
    {"sun_in_view_at_start", kFlag, [](const C& c) { return Cell(c.sun_in_view_at_start); }},
    {"initial_alpha_deg", kReal, [](const C& c) { return Cell(c.initial_alpha_deg); }},
    {"initial_rate_deg_s", kReal, [](const C& c) { return Cell(c.initial_rate_deg_s); }},
    {"max_alpha_err_deg", kReal, [](const C& c) { return Cell(c.max_alpha_err_deg); }},
    {"max_phi_err_deg", kReal, [](const C& c) { return Cell(c.max_phi_err_deg); }},
    {"final_pointing_err_deg", kReal, [](const C& c) { return Cell(c.final_pointing_err_deg); }},
    {"final_rate_deg_s", kReal, [](const C& c) { return Cell(c.final_rate_deg_s); }},
    {"sim_time_s", kReal, [](const C& c) { return Cell(c.sim_time_s); }},
    {"inconsistent_readings", kInteger, [](const C& c) { return Cell(c.inconsistent_readings); }},
    {"eclipse_at_start", kFlag, [](const C& c) { return Cell(c.eclipse_at_start); }},
    {"eclipse_s", kReal, [](const C& c) { return Cell(c.eclipse_s); }},
    {"orbit_phase_deg", kReal, [](const C& c) { return Optional(c.orbit_phase_deg); }},
    {"epoch_offset_s", kReal, [](const C& c) { return Optional(c.epoch_offset_s); }},
    {"fault", kText, [](const C& c) { return Cell(c.fault); }},
    {"detected", kText, [](const C& c) { return Cell(c.detected); }},
};

}  // namespace

std::span<const Column<campaign::CaseRecord>> CaseColumns() { return kCaseColumns; }

std::string FormatCaseRow(const campaign::CaseRecord& c) {
  std::string row;
  AppendCsvRow(CaseColumns(), c, &row);
  return row;
}

namespace {

// A finite number in [low, high].
bool ParseIn(std::string_view text, double low, double high, double* value) {
  return ParseNumber(text, value) && std::isfinite(*value) && *value >= low && *value <= high;
}

bool ParseBool(std::string_view text, bool* value) {
  if (text == "true") return *value = true, true;
  if (text == "false") return *value = false, true;
  return false;
}

// Splits at the first `count - 1` commas; the last field keeps any further commas.
std::vector<std::string_view> Split(std::string_view line, std::size_t count) {
  std::vector<std::string_view> f;
  std::size_t start = 0;
  while (f.size() + 1 < count) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) break;
    f.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  f.push_back(line.substr(start));
  return f;
}

constexpr double kInf = HUGE_VAL;

// The complete lines of `text` (each without its newline) and the bytes they cover.
std::vector<std::string_view> CompleteLines(std::string_view text, std::size_t* bytes) {
  const std::size_t last = text.rfind('\n');
  *bytes = last == std::string_view::npos ? 0 : last + 1;
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start < *bytes;) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// Why `line` is not the header: an older version's has the first columns of this one's.
std::string CasesHeaderError(std::string_view line) {
  const std::string_view header = kCasesHeader;
  if (line.empty() || !header.starts_with(line) || header[line.size()] != ',')
    return "cases.csv:1 is not the cases.csv header";
  return fmt::format(
      "cases.csv:1 is the header of an older version's cases.csv, without the columns {}; "
      "this version cannot resume it: start the campaign in a new folder",
      header.substr(line.size() + 1));
}

// The orbit's columns: both empty (no orbit), or a phase in [0, 360] deg and a finite offset.
bool ParseOrbitColumns(std::string_view phase, std::string_view offset, campaign::CaseRecord* c) {
  if (phase.empty() && offset.empty()) return true;
  double phase_deg = 0.0, offset_s = 0.0;
  if (!ParseIn(phase, 0.0, 360.0, &phase_deg) || !ParseIn(offset, -kInf, kInf, &offset_s))
    return false;
  c->orbit_phase_deg = phase_deg;
  c->epoch_offset_s = offset_s;
  return true;
}

}  // namespace

std::optional<campaign::CaseRecord> ParseCaseRow(std::string_view line) {
  const std::vector<std::string_view> f = Split(line, 22);
  if (f.size() != 21) return std::nullopt;
  campaign::CaseRecord c;
  double acquisition = 0.0;
  const bool ok =
      ParseNumber(f[0], &c.case_index) && c.case_index >= 0 &&
      ParseNumber(f[1], &c.campaign_seed) && ParseBool(f[2], &c.success) &&
      (f[3].empty() || ParseIn(f[3], 0.0, kInf, &acquisition)) &&
      ParseIn(f[4], 0.0, kInf, &c.fuel_kg) && ParseNumber(f[5], &c.pulses) && c.pulses >= 0 &&
      ParseBool(f[6], &c.sun_in_view_at_start) && ParseIn(f[7], 0.0, 180.0, &c.initial_alpha_deg) &&
      ParseIn(f[8], 0.0, kInf, &c.initial_rate_deg_s) &&
      ParseIn(f[9], 0.0, 180.0, &c.max_alpha_err_deg) &&
      ParseIn(f[10], 0.0, 180.0, &c.max_phi_err_deg) &&
      ParseIn(f[11], 0.0, 180.0, &c.final_pointing_err_deg) &&
      ParseIn(f[12], 0.0, kInf, &c.final_rate_deg_s) && ParseIn(f[13], 0.0, kInf, &c.sim_time_s) &&
      ParseNumber(f[14], &c.inconsistent_readings) && c.inconsistent_readings >= 0 &&
      ParseBool(f[15], &c.eclipse_at_start) && ParseIn(f[16], 0.0, kInf, &c.eclipse_s) &&
      ParseOrbitColumns(f[17], f[18], &c) && fault::ParseLabels(f[19]).has_value() &&
      fault::ParseDetectionLabels(f[20]).has_value();
  if (!ok || c.success != !f[3].empty()) return std::nullopt;
  if (!f[3].empty()) c.acquisition_time_s = acquisition;
  c.fault = std::string(f[19]);
  c.detected = std::string(f[20]);
  return c;
}

std::string FormatFailureRow(const campaign::CaseRecord& c) {
  std::string quoted = "\"";
  for (char ch : c.failure) {
    if (ch == '"')
      quoted += "\"\"";
    else if (ch == '\n' || ch == '\r')
      quoted += ' ';
    else
      quoted += ch;
  }
  quoted += '"';
  return fmt::format("{},{},{}\n", c.case_index, c.campaign_seed, quoted);
}

std::optional<FailureRow> ParseFailureRow(std::string_view line) {
  const std::vector<std::string_view> f = Split(line, 3);
  if (f.size() != 3) return std::nullopt;
  FailureRow row;
  if (!ParseNumber(f[0], &row.case_index) || row.case_index < 0 ||
      !ParseNumber(f[1], &row.campaign_seed)) {
    return std::nullopt;
  }
  const std::string_view q = f[2];
  if (q.size() < 2 || q.front() != '"' || q.back() != '"') return std::nullopt;
  for (std::size_t i = 1; i + 1 < q.size(); ++i) {
    if (q[i] == '\n' || q[i] == '\r') return std::nullopt;
    if (q[i] == '"') {
      if (i + 2 >= q.size() || q[i + 1] != '"') return std::nullopt;  // a lone quote
      ++i;
    }
    row.reason += q[i];
  }
  if (row.reason.empty()) return std::nullopt;
  return row;
}

FinishedCases ReadFinishedCases(std::string_view cases_text, std::string_view failures_text,
                                std::uint64_t seed, long cases) {
  FinishedCases finished;
  const auto seed_error = [&](const char* file, std::size_t number, std::uint64_t other) {
    return CasesCsvError(
        fmt::format("{}:{} has seed {}, this campaign has seed {}", file, number, other, seed));
  };
  const auto beyond = [&](const char* file, std::size_t number, long k) {
    return CasesCsvError(fmt::format("{}:{}: case {} is beyond this campaign's {} cases (0..{})",
                                     file, number, k, cases, cases - 1));
  };
  struct Reason {
    std::string text;
    std::size_t line;   // 1-based line number in failures.csv
    std::size_t start;  // its first byte
    bool used = false;
  };
  std::map<long, Reason> reasons;
  const std::vector<std::string_view> failure_lines =
      CompleteLines(failures_text, &finished.failures_bytes);
  long last_reason = -1;
  for (std::size_t i = 0; i < failure_lines.size(); ++i) {
    if (i == 0) {
      if (failure_lines[0] != kFailuresHeader)
        throw CasesCsvError("failures.csv:1 is not the failures.csv header");
      continue;
    }
    const auto row = ParseFailureRow(failure_lines[i]);
    if (!row) throw CasesCsvError(fmt::format("failures.csv:{} is not a failures.csv row", i + 1));
    if (row->campaign_seed != seed) throw seed_error("failures.csv", i + 1, row->campaign_seed);
    if (row->case_index >= cases) throw beyond("failures.csv", i + 1, row->case_index);
    const std::size_t start =
        static_cast<std::size_t>(failure_lines[i].data() - failures_text.data());
    const auto [it, inserted] = reasons.emplace(row->case_index, Reason{row->reason, i + 1, start});
    if (!inserted) {
      throw CasesCsvError(
          fmt::format("failures.csv:{}: case {} has a second reason (the first is "
                      "at line {})",
                      i + 1, row->case_index, it->second.line));
    }
    last_reason = row->case_index;
  }
  const std::vector<std::string_view> lines = CompleteLines(cases_text, &finished.cases_bytes);
  std::map<long, std::size_t> seen;  // case -> its line
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i == 0) {
      if (lines[0] != kCasesHeader) throw CasesCsvError(CasesHeaderError(lines[0]));
      continue;
    }
    auto record = ParseCaseRow(lines[i]);
    if (!record) throw CasesCsvError(fmt::format("cases.csv:{} is not a cases.csv row", i + 1));
    if (record->campaign_seed != seed) throw seed_error("cases.csv", i + 1, record->campaign_seed);
    if (record->case_index >= cases) throw beyond("cases.csv", i + 1, record->case_index);
    if (const auto [it, inserted] = seen.emplace(record->case_index, i + 1); !inserted) {
      const bool same = lines[it->second - 1] == lines[i];
      throw CasesCsvError(fmt::format(
          "cases.csv:{}: case {} has a second row, {} the one at "
          "line {}",
          i + 1, record->case_index, same ? "a copy of" : "different from", it->second));
    }
    if (const auto reason = reasons.find(record->case_index); reason != reasons.end()) {
      if (record->success) {
        throw CasesCsvError(
            fmt::format("cases.csv:{}: case {} succeeded, but failures.csv gives it a failure",
                        i + 1, record->case_index));
      }
      record->failure = reason->second.text;
      reason->second.used = true;
    }
    finished.records.push_back(std::move(*record));
  }
  // A reason is written just before its case's row, so a kill between the two leaves the
  // last reason without a row: that one is cut (the case reruns). Any other is an error.
  for (const auto& [k, reason] : reasons) {
    if (reason.used) continue;
    if (k == last_reason) {
      finished.failures_bytes = reason.start;
      continue;
    }
    throw CasesCsvError(fmt::format("failures.csv:{}: case {} has a reason but no row in cases.csv",
                                    reason.line, k));
  }
  return finished;
}

}  // namespace heliotrope::io

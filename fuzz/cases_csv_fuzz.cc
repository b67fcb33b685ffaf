// libFuzzer target: the cases.csv / failures.csv reader that `campaign --resume` uses.
//
// Input: the bytes of a cases.csv, optionally followed by a NUL byte and the bytes of a
// failures.csv (campaign seed 1, 1,000 cases).
//
// Properties: ReadFinishedCases either throws CasesCsvError with a one-line message or
// returns records that are all well formed — a case below 1,000 at most once, finite
// numbers, a failure reason only on a failed case — each of which writes back to a row that
// reads back to the same row (and failure row); the kept byte counts end on a line break;
// the kept failures.csv holds exactly one reason per record with a failure.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>

#include "fuzz/fuzz_check.h"
#include "heliotrope/io/cases_csv.h"

namespace io = heliotrope::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string_view cases = input.substr(0, nul);
  const std::string_view failures =
      nul == std::string_view::npos ? std::string_view() : input.substr(nul + 1);
  io::FinishedCases finished;
  try {
    finished = io::ReadFinishedCases(cases, failures, 1, 1000);
  } catch (const io::CasesCsvError& error) {
    const std::string_view message = error.what();
    FUZZ_CHECK(!message.empty() && message.find('\n') == std::string_view::npos,
               "the error is not one line: %s", error.what());
    return 0;
  }
  FUZZ_CHECK(finished.cases_bytes <= cases.size() &&
                 (finished.cases_bytes == 0 || cases[finished.cases_bytes - 1] == '\n'),
             "cases.csv kept %zu of %zu bytes, not ending on a line break", finished.cases_bytes,
             cases.size());
  FUZZ_CHECK(finished.failures_bytes <= failures.size() &&
                 (finished.failures_bytes == 0 || failures[finished.failures_bytes - 1] == '\n'),
             "failures.csv kept %zu bytes, not ending on a line break", finished.failures_bytes);
  long kept_reasons = 0, failed_records = 0;
  for (std::size_t i = 0; i < finished.failures_bytes; ++i) kept_reasons += failures[i] == '\n';
  kept_reasons = std::max(0L, kept_reasons - 1);  // the header
  for (const auto& r : finished.records) failed_records += !r.failure.empty();
  FUZZ_CHECK(kept_reasons == failed_records, "%ld reasons kept for %ld failed records",
             kept_reasons, failed_records);
  std::set<long> seen;
  for (const auto& r : finished.records) {
    FUZZ_CHECK(r.case_index >= 0 && r.case_index < 1000 && seen.insert(r.case_index).second,
               "case %ld out of range or twice", r.case_index);
    FUZZ_CHECK(r.campaign_seed == 1, "seed %llu", static_cast<unsigned long long>(r.campaign_seed));
    for (double v :
         {r.fuel_kg, r.initial_alpha_deg, r.initial_rate_deg_s, r.max_alpha_err_deg,
          r.max_phi_err_deg, r.final_pointing_err_deg, r.final_rate_deg_s, r.sim_time_s}) {
      FUZZ_CHECK(std::isfinite(v) && v >= 0.0, "case %ld: a value %g", r.case_index, v);
    }
    FUZZ_CHECK(r.success == r.acquisition_time_s.has_value(), "case %ld: success and time",
               r.case_index);
    FUZZ_CHECK(r.failure.empty() || !r.success, "case %ld: a success with a failure", r.case_index);
    std::string row = io::FormatCaseRow(r);
    row.pop_back();
    const auto back = io::ParseCaseRow(row);
    FUZZ_CHECK(back.has_value(), "case %ld: its row does not read back: %s", r.case_index,
               row.c_str());
    FUZZ_CHECK(io::FormatCaseRow(*back) == row + "\n", "case %ld: the row changes: %s",
               r.case_index, row.c_str());
    if (!r.failure.empty()) {
      std::string failure_row = io::FormatFailureRow(r);
      failure_row.pop_back();
      const auto failure = io::ParseFailureRow(failure_row);
      FUZZ_CHECK(failure.has_value() && failure->reason == r.failure,
                 "case %ld: its failure row does not read back: %s", r.case_index,
                 failure_row.c_str());
    }
  }
  return 0;
}

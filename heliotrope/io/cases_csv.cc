#include "heliotrope/io/cases_csv.h"

#include <fmt/format.h>

#include <charconv>
#include <vector>

namespace heliotrope::io {

std::string FormatCaseRow(const campaign::CaseRecord& c) {
  return fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.case_index, c.campaign_seed,
      c.success ? "true" : "false",
      c.acquisition_time_s ? fmt::format("{}", *c.acquisition_time_s) : std::string(), c.fuel_kg,
      c.pulses, c.sun_in_view_at_start ? "true" : "false", c.initial_alpha_deg,
      c.initial_rate_deg_s, c.max_alpha_err_deg, c.max_phi_err_deg, c.final_pointing_err_deg,
      c.final_rate_deg_s, c.sim_time_s);
}

namespace {

template <typename T>
bool ParseNumber(std::string_view text, T* value) {
  if (text.empty()) return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

bool ParseBool(std::string_view text, bool* value) {
  if (text == "true") return *value = true, true;
  if (text == "false") return *value = false, true;
  return false;
}

}  // namespace

std::optional<campaign::CaseRecord> ParseCaseRow(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    f.push_back(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (f.size() != 14) return std::nullopt;
  campaign::CaseRecord c;
  double acquisition = 0.0;
  const bool ok =
      ParseNumber(f[0], &c.case_index) && c.case_index >= 0 &&
      ParseNumber(f[1], &c.campaign_seed) && ParseBool(f[2], &c.success) &&
      (f[3].empty() || ParseNumber(f[3], &acquisition)) && ParseNumber(f[4], &c.fuel_kg) &&
      ParseNumber(f[5], &c.pulses) && ParseBool(f[6], &c.sun_in_view_at_start) &&
      ParseNumber(f[7], &c.initial_alpha_deg) && ParseNumber(f[8], &c.initial_rate_deg_s) &&
      ParseNumber(f[9], &c.max_alpha_err_deg) && ParseNumber(f[10], &c.max_phi_err_deg) &&
      ParseNumber(f[11], &c.final_pointing_err_deg) && ParseNumber(f[12], &c.final_rate_deg_s) &&
      ParseNumber(f[13], &c.sim_time_s);
  if (!ok || c.success != !f[3].empty()) return std::nullopt;
  if (!f[3].empty()) c.acquisition_time_s = acquisition;
  return c;
}

}  // namespace heliotrope::io

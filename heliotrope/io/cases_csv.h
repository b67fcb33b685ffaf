#pragma once
/// cases.csv, the campaign's results: one row per case, numbers in shortest round-trip form
/// so that a row read back (by --resume) is exactly the row written.

#include <optional>
#include <string>
#include <string_view>

#include "heliotrope/campaign/runner.h"

namespace heliotrope::io {

inline constexpr const char* kCasesHeader =
    "case,seed,success,acquisition_time_s,fuel_kg,pulses,sun_in_view_at_start,initial_alpha_deg,"
    "initial_rate_deg_s,max_alpha_err_deg,max_phi_err_deg,final_pointing_err_deg,final_rate_deg_s,"
    "sim_time_s";

/// One row and its newline; acquisition_time_s is empty for a failed case.
std::string FormatCaseRow(const campaign::CaseRecord& record);

/// The record of a row (without its newline), or nothing when it is not a well-formed row.
std::optional<campaign::CaseRecord> ParseCaseRow(std::string_view line);

}  // namespace heliotrope::io

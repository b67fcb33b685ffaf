#pragma once
/// cases.csv, the campaign's results: one row per case, numbers in shortest round-trip form
/// so that a row read back (by --resume) is exactly the row written. failures.csv beside it
/// gives the reason of every case that failed internally (an error, a non-finite state).

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "heliotrope/campaign/runner.h"
#include "heliotrope/io/table.h"

namespace heliotrope::io {

inline constexpr const char* kCasesHeader =
    "case,seed,success,acquisition_time_s,fuel_kg,pulses,sun_in_view_at_start,initial_alpha_deg,"
    "initial_rate_deg_s,max_alpha_err_deg,max_phi_err_deg,final_pointing_err_deg,final_rate_deg_s,"
    "sim_time_s,inconsistent_readings,eclipse_at_start,eclipse_s,orbit_phase_deg,epoch_offset_s,fault,"
    "detected";
inline constexpr const char* kFailuresHeader = "case,seed,reason";

/// cases.csv's columns (kCasesHeader's names): what each holds and how a record gives it.
std::span<const Column<campaign::CaseRecord>> CaseColumns();

/// One row and its newline; acquisition_time_s is empty for a failed case.
std::string FormatCaseRow(const campaign::CaseRecord& record);

/// The record of a row (without its newline), or nothing when it is not a well-formed row:
/// 21 fields, finite numbers in their ranges (angles 0..180 deg, counts and times >= 0), an
/// acquisition time exactly when success is true, the orbit's two columns both empty (no
/// orbit) or both numbers (a phase 0..360 deg, any finite offset), the faults as
/// fault::ParseLabels reads them, the detections as fault::ParseDetectionLabels does.
std::optional<campaign::CaseRecord> ParseCaseRow(std::string_view line);

/// The failures.csv row of a record with a failure: case, seed and the reason as a quoted
/// CSV field (line breaks become spaces), and its newline.
std::string FormatFailureRow(const campaign::CaseRecord& record);

struct FailureRow {
  long case_index = 0;
  std::uint64_t campaign_seed = 0;
  std::string reason;
};

/// A failures.csv row (without its newline), or nothing when it is not well formed.
std::optional<FailureRow> ParseFailureRow(std::string_view line);

/// A cases.csv or failures.csv that --resume cannot use; the message starts with the file's
/// name and line ("cases.csv:12 is not a cases.csv row").
class CasesCsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FinishedCases {
  std::vector<campaign::CaseRecord> records;  ///< one per case, in file order
  std::size_t cases_bytes = 0;     ///< cases.csv up to its last newline (a kill's cut-off)
  std::size_t failures_bytes = 0;  ///< failures.csv up to the same, less a last reason
                                   ///< whose row a kill kept from being written
};

/// The finished cases of an interrupted campaign with `seed` and `cases`, from the texts of
/// its cases.csv and failures.csv (either may be empty); failure reasons are attached to
/// their cases. Only what a kill can leave is repaired: a last line without its newline,
/// and in failures.csv a last reason whose case has no row (reasons are written first);
/// both are counted out of *_bytes. Anything else that is wrong throws CasesCsvError naming
/// the file, the line and what is wrong: a wrong header, a malformed row, another seed, a
/// case number >= `cases`, a second row (or reason) for a case, a reason for a case that
/// succeeded, a reason for a case with no row that is not the last.
FinishedCases ReadFinishedCases(std::string_view cases_text, std::string_view failures_text,
                                std::uint64_t seed, long cases);

}  // namespace heliotrope::io

#pragma once
/// Runs campaign cases on threads. Each case is built from (campaign seed, case index) alone
/// and run by one worker, so the result of every case is independent of the thread count.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::campaign {

/// One row of cases.csv.
struct CaseRecord {
  long case_index = 0;
  std::uint64_t campaign_seed = 0;
  bool success = false;
  std::optional<double> acquisition_time_s;
  double fuel_kg = 0.0;
  long pulses = 0;
  bool sun_in_view_at_start = false;
  double initial_alpha_deg = 0.0;   ///< [deg] true off-boresight angle of the Sun at t = 0
  double initial_rate_deg_s = 0.0;  ///< [deg/s] |ω| at t = 0
  double max_alpha_err_deg = 0.0;
  double max_phi_err_deg = 0.0;
  double final_pointing_err_deg = 0.0;
  double final_rate_deg_s = 0.0;
  double sim_time_s = 0.0;
};

/// The record of a finished run of case `case_index` (scenario `s`, result `r`).
CaseRecord MakeRecord(const sim::Scenario& s, const sim::RunResult& r, std::uint64_t campaign_seed,
                      long case_index);

/// Runs case `case_index` and makes its record.
CaseRecord RunCase(const sim::Scenario& base, const DispersionParams& dispersion,
                   std::uint64_t campaign_seed, long case_index);

/// Runs `cases` on `threads` workers; `done` is called (from the worker, under a lock, so one
/// call at a time) with each record as its case finishes. `stop` (optional) is polled
/// between cases: when it returns true no new case starts. The first failure stops the run
/// and is rethrown; a ParameterError's field then starts with "case K: ".
void RunCases(const sim::Scenario& base, const DispersionParams& dispersion,
              std::uint64_t campaign_seed, const std::vector<long>& cases, int threads,
              const std::function<void(const CaseRecord&)>& done,
              const std::function<bool()>& stop = {});

}  // namespace heliotrope::campaign

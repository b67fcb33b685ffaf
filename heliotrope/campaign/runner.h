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
  long inconsistent_readings = 0;  ///< sim::RunResult::inconsistent_readings
  bool eclipse_at_start = false;   ///< sim::RunResult::eclipse_at_start
  double eclipse_s = 0.0;          ///< [s] sim::RunResult::eclipse_s
  /// [deg] With an orbit: the case's orbit.true_anomaly at orbit.epoch_utc, in [0, 360) (the
  /// drawn orbit phase, or the configured one when dispersion.orbit_phase is off); none
  /// without an orbit (central_body "none").
  std::optional<double> orbit_phase_deg;
  /// [s] With an orbit: the case's orbit.epoch_offset_s (the drawn start within
  /// dispersion.epoch_window_days, or the configured one); none without an orbit.
  std::optional<double> epoch_offset_s;
  /// The case's injected faults (fault::Labels: "none", "cell2:stuck@35.2", ...): the
  /// configured ones, then the drawn one
  std::string fault = "none";
  /// What the FDIR decided (fault::DetectionLabels: "none", "cell2@35.3", "thruster?@41.2")
  std::string detected = "none";
  /// Empty, or why the case failed internally: the error it threw, or a non-finite state
  /// (sim::RunResult::failure). Such a case is recorded as failed and the campaign goes on.
  std::string failure;
};

/// The record of a finished run of case `case_index` (scenario `s`, result `r`).
CaseRecord MakeRecord(const sim::Scenario& s, const sim::RunResult& r, std::uint64_t campaign_seed,
                      long case_index);

/// Runs case `case_index` and makes its record. Never throws for a case that cannot run:
/// its error becomes the record's `failure` (with success false and the figures known so far).
CaseRecord RunCase(const sim::Scenario& base, const DispersionParams& dispersion,
                   std::uint64_t campaign_seed, long case_index);

/// How one case is run: RunCase, or a stand-in (tests).
using CaseFunction =
    std::function<CaseRecord(const sim::Scenario&, const DispersionParams&, std::uint64_t, long)>;

/// Runs `cases` on `threads` workers; `done` is called (from the worker, under a lock, so one
/// call at a time) with each record as its case finishes. `stop` (optional) is polled
/// between cases: when it returns true no new case starts. A case that throws (from `run`)
/// is recorded as failed with the error as its reason; an error thrown by `done` (the
/// caller's own, e.g. a full disk) stops the campaign and is rethrown.
void RunCases(const sim::Scenario& base, const DispersionParams& dispersion,
              std::uint64_t campaign_seed, const std::vector<long>& cases, int threads,
              const std::function<void(const CaseRecord&)>& done,
              const std::function<bool()>& stop = {}, const CaseFunction& run = RunCase);

}  // namespace heliotrope::campaign

#include "heliotrope/campaign/runner.h"

#include <exception>
#include <mutex>
#include <optional>
#include <string>

#include "heliotrope/core/parallel.h"
#include "heliotrope/fault/fault.h"
#include "heliotrope/fault/fdir.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::campaign {

namespace {

// The record of a case that threw: failed, with the figures of its scenario if it was made.
CaseRecord FailedRecord(const sim::Scenario* s, std::uint64_t campaign_seed, long case_index,
                        std::string reason) {
  CaseRecord c;
  c.case_index = case_index;
  c.campaign_seed = campaign_seed;
  if (s != nullptr && s->q_NB.coeffs().allFinite() && s->w_NB_B.allFinite()) {
    const sim::RunResult none;
    c = MakeRecord(*s, none, campaign_seed, case_index);
  }
  c.success = false;
  c.acquisition_time_s.reset();
  c.failure = reason.empty() ? std::string("an unknown error") : std::move(reason);
  return c;
}

}  // namespace

CaseRecord RunCase(const sim::Scenario& base, const DispersionParams& dispersion,
                   std::uint64_t campaign_seed, long case_index) {
  std::optional<sim::Scenario> s;
  try {
    s = MakeCase(base, dispersion, campaign_seed, case_index);
    return MakeRecord(*s, sim::RunSimulation(*s), campaign_seed, case_index);
  } catch (const std::exception& error) {
    return FailedRecord(s ? &*s : nullptr, campaign_seed, case_index, error.what());
  } catch (...) {
    return FailedRecord(s ? &*s : nullptr, campaign_seed, case_index, {});
  }
}

CaseRecord MakeRecord(const sim::Scenario& s, const sim::RunResult& r, std::uint64_t campaign_seed,
                      long case_index) {
  // The Sun at t = 0 where the run saw it (an environment's), else the scenario's.
  const Eigen::Vector3d sun_N0 = r.initial_sun_N.value_or(s.sun_N.normalized());
  const Eigen::Vector3d sun_S0 = s.sensor_mount.R_BS.transpose() * (s.q_NB.conjugate() * sun_N0);
  CaseRecord c;
  c.case_index = case_index;
  c.campaign_seed = campaign_seed;
  c.success = r.success;
  c.acquisition_time_s = r.acquisition_time_s;
  c.fuel_kg = r.fuel_kg;
  c.pulses = r.pulses;
  c.sun_in_view_at_start = r.sun_in_view_at_start;
  c.initial_alpha_deg = RadToDeg(OffBoresightAngle(sun_S0));
  c.initial_rate_deg_s = RadToDeg(s.w_NB_B.norm());
  c.max_alpha_err_deg = RadToDeg(r.max_alpha_err_rad);
  c.max_phi_err_deg = RadToDeg(r.max_phi_err_rad);
  c.final_pointing_err_deg = RadToDeg(r.final_pointing_err_rad);
  c.final_rate_deg_s = RadToDeg(r.final_rate_rad_s);
  c.sim_time_s = r.sim_time_s;
  c.inconsistent_readings = r.inconsistent_readings;
  c.eclipse_at_start = r.eclipse_at_start;
  c.eclipse_s = r.eclipse_s;
  if (s.orbit.central_body != "none") {
    c.orbit_phase_deg = RadToDeg(WrapTwoPi(s.orbit.true_anomaly_rad));
    c.epoch_offset_s = s.orbit.epoch_offset_s;
  }
  c.fault = fault::Labels(s.faults);
  c.detected = fault::DetectionLabels(r.fdir_events);
  c.failure = r.failure;
  return c;
}

void RunCases(const sim::Scenario& base, const DispersionParams& dispersion,
              std::uint64_t campaign_seed, const std::vector<long>& cases, int threads,
              const std::function<void(const CaseRecord&)>& done, const std::function<bool()>& stop,
              const CaseFunction& run) {
  std::mutex lock;      // one call of `done` at a time
  bool failed = false;  // `done` threw: no record after that one
  ParallelFor(static_cast<long>(cases.size()), threads, [&](long i) {
    if (stop && stop()) return;
    const long case_index = cases[static_cast<std::size_t>(i)];
    CaseRecord record;
    try {
      record = run(base, dispersion, campaign_seed, case_index);
    } catch (const std::exception& error) {
      record = FailedRecord(nullptr, campaign_seed, case_index, error.what());
    } catch (...) {
      record = FailedRecord(nullptr, campaign_seed, case_index, {});
    }
    const std::lock_guard<std::mutex> guard(lock);
    if (failed) return;
    try {
      done(record);
    } catch (...) {
      failed = true;
      throw;  // ParallelFor stops the workers and rethrows it
    }
  });
}

}  // namespace heliotrope::campaign

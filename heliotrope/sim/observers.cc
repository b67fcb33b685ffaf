#include "heliotrope/sim/observers.h"

#include <algorithm>
#include <cmath>

#include "heliotrope/math/angles.h"

namespace heliotrope::sim {

bool EstimateStatistics::Observe(const SpacecraftModel& model, const RunState& /*state*/,
                                 const Cycle& cycle) {
  const estimation::SunEstimate& estimate = cycle.estimate;
  const Eigen::Vector3d& sun_S = cycle.sun_S;
  inconsistent_ += estimate.status == estimation::EstimateStatus::kInconsistent;
  if (cycle.t_ns == 0) sun_in_view_at_start_ = estimate.ok();
  if (estimate.ok() && !first_in_view_s_) first_in_view_s_ = cycle.t_s;
  // An estimate equal to the truth to 1e-15 (the exact cases, all of hold) adds no error:
  // skip its angles, which are most of a cycle's cost.
  if (!estimate.ok() || !((estimate.sun_S - sun_S).squaredNorm() > 1e-30)) return false;
  const double alpha_true = OffBoresightAngle(sun_S);
  const double angle_err = AngleBetween(estimate.sun_S, sun_S);
  max_angle_err_rad_ = std::max(max_angle_err_rad_, angle_err);
  if (cycle.t_s >= *first_in_view_s_ + 10.0)
    max_angle_err_after_10s_rad_ = std::max(max_angle_err_after_10s_rad_, angle_err);
  max_alpha_err_rad_ = std::max(max_alpha_err_rad_, std::abs(estimate.alpha() - alpha_true));
  if (alpha_true >= model.scenario.phi_err_min_alpha_rad) {
    max_phi_err_rad_ =
        std::max(max_phi_err_rad_, std::abs(WrapPi(estimate.phi() - Azimuth(sun_S))));
  }
  return false;
}

void EstimateStatistics::Report(RunResult* result) {
  result->sun_in_view_at_start = sun_in_view_at_start_;
  result->inconsistent_readings = inconsistent_;
  result->max_alpha_err_rad = max_alpha_err_rad_;
  result->max_phi_err_rad = max_phi_err_rad_;
  result->max_angle_err_rad = max_angle_err_rad_;
  result->max_angle_err_after_10s_rad = max_angle_err_after_10s_rad_;
}

ModeLog::ModeLog() { modes_.reserve(kReserved); }

bool ModeLog::Observe(const SpacecraftModel& /*model*/, const RunState& /*state*/,
                      const Cycle& cycle) {
  if (cycle.commanded && (modes_.empty() || modes_.back().mode != cycle.mode))
    modes_.push_back({cycle.t_s, cycle.mode});
  return false;
}

void ModeLog::Report(RunResult* result) { result->modes = modes_; }

SuccessMonitor::SuccessMonitor() {
  pending_exits_ns_.reserve(kReserved);
  reacquisitions_s_.reserve(kReserved);
}

// The light's figures: first visibility, time in eclipse, eclipse exits after success.
void SuccessMonitor::WatchLight(const SpacecraftModel& model, const Cycle& cycle) {
  const double fraction = cycle.sun.fraction;
  if (first_visible_ns_ < 0 && fraction > 0.0) first_visible_ns_ = cycle.t_ns;
  const bool shadow = fraction < 1.0;
  if (cycle.t_ns == 0) eclipse_at_start_ = shadow;
  if (shadow) {
    eclipse_ns_ += model.period_ns;
  } else if (in_eclipse_ && success_) {
    pending_exits_ns_.push_back(cycle.t_ns);
  }
  in_eclipse_ = shadow;
}

bool SuccessMonitor::Observe(const SpacecraftModel& model, const RunState& state,
                             const Cycle& cycle) {
  // Without an environment the Sun is in full light throughout: visible from the first cycle,
  // never eclipsed (what WatchLight would find, without its work every cycle).
  if (model.environment) {
    WatchLight(model, cycle);
  } else if (first_visible_ns_ < 0) {
    first_visible_ns_ = cycle.t_ns;
  }
  const bool good =
      cycle.sun_B.dot(model.controller.params().e_target_B) >= model.cos_success_angle &&
      state.x.w_NB_B.cwiseAbs().maxCoeff() <= model.scenario.success.rate_rad_s &&
      cycle.sun.fraction >= 1.0;
  if (!good) {
    window_start_ns_ = -1;
  } else if (window_start_ns_ < 0) {
    window_start_ns_ = cycle.t_ns;
  }
  if (window_start_ns_ < 0 || cycle.t_ns - window_start_ns_ < model.window_ns) return false;
  if (!success_) {
    success_ = true;
    // (The Sun is visible by the window's start: it is in full sunlight then.)
    acquisition_time_s_ = static_cast<double>(window_start_ns_ - first_visible_ns_) / 1e9;
    return model.scenario.stop_at_success;
  }
  // Every exit before this window's start (a shadow breaks a window, so all pending ones).
  for (const std::int64_t exit_ns : pending_exits_ns_)
    reacquisitions_s_.push_back(static_cast<double>(window_start_ns_ - exit_ns) / 1e9);
  pending_exits_ns_.clear();
  return false;
}

void SuccessMonitor::Report(RunResult* result) {
  result->success = success_;
  result->acquisition_time_s = acquisition_time_s_;
  result->eclipse_s = static_cast<double>(eclipse_ns_) / 1e9;
  result->eclipse_at_start = eclipse_at_start_;
  result->sun_first_visible_s.reset();
  if (first_visible_ns_ >= 0)
    result->sun_first_visible_s = static_cast<double>(first_visible_ns_) / 1e9;
  result->reacquisitions_after_eclipse_s = reacquisitions_s_;
  result->reacquisition_incomplete = !pending_exits_ns_.empty();
  result->max_reacquisition_after_eclipse_s.reset();
  if (!reacquisitions_s_.empty()) {
    result->max_reacquisition_after_eclipse_s =
        *std::max_element(reacquisitions_s_.begin(), reacquisitions_s_.end());
  }
}

namespace {

// [-] The body at `r_km` from the spacecraft, in B, and [rad] its disc's angular radius;
// zero for an unknown body (r_km zero) or one the spacecraft is inside.
void BodyInView(const Eigen::Quaterniond& q_NB, const Eigen::Vector3d& r_km, double radius_km,
                Eigen::Vector3d* in_B, double* radius_rad) {
  const double d_km = r_km.norm();
  if (!(d_km > radius_km)) return;
  *in_B = q_NB.conjugate() * (r_km / d_km);
  *radius_rad = std::asin(radius_km / d_km);
}

}  // namespace

bool TraceRecorder::Observe(const SpacecraftModel& model, const RunState& state,
                            const Cycle& cycle) {
  const double i_max = model.sensor.params().i_max;
  const estimation::SunEstimate& estimate = cycle.estimate;
  std::uint32_t thrusters_on = 0;
  for (int k = 0; k < state.n_pulses; ++k)
    thrusters_on |= 1U << state.pulses[static_cast<std::size_t>(k)].thruster;
  Eigen::Vector3d moon_B = Eigen::Vector3d::Zero(), earth_B = Eigen::Vector3d::Zero();
  double moon_radius_rad = 0.0, earth_radius_rad = 0.0;
  if (model.environment) {
    BodyInView(state.x.q_NB, cycle.sun.moon_km, environment::kMoonRadiusKm, &moon_B,
               &moon_radius_rad);
    BodyInView(state.x.q_NB, cycle.sun.earth_km, environment::kEarthRadiusKm, &earth_B,
               &earth_radius_rad);
  }
  trace_({.t_s = cycle.t_s,
          .alpha_true_rad = OffBoresightAngle(cycle.sun_S),
          .phi_true_rad = Azimuth(cycle.sun_S),
          .estimate_valid = estimate.ok(),
          .alpha_est_rad = estimate.alpha(),
          .phi_est_rad = estimate.phi(),
          .sun_B = cycle.sun_B,
          .w_B = state.x.w_NB_B,
          .q_NB = state.x.q_NB,
          .mode = cycle.mode,
          .lit = estimate.lit,
          .fuel_kg = state.tally.fuel_kg,
          .sun_fraction = cycle.sun.fraction,
          .fdir_flags = state.fdir.flags,
          .fdir_excluded_face = state.fdir.excluded_face,
          .fdir_closed = state.fdir.closed,
          .fdir_testing = state.fdir.testing >= 0
                              ? state.fdir.candidates[static_cast<std::size_t>(state.fdir.testing)]
                              : -1,
          .albedo = {cycle.albedo[0] / i_max, cycle.albedo[1] / i_max, cycle.albedo[2] / i_max,
                     cycle.albedo[3] / i_max},
          .currents = {cycle.sensed[0] / i_max, cycle.sensed[1] / i_max, cycle.sensed[2] / i_max,
                       cycle.sensed[3] / i_max},
          .thrusters_on = thrusters_on,
          .moon_B = moon_B,
          .earth_B = earth_B,
          .moon_radius_rad = moon_radius_rad,
          .earth_radius_rad = earth_radius_rad});
  return false;
}

}  // namespace heliotrope::sim

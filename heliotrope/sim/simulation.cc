#include "heliotrope/sim/simulation.h"

#include <fmt/format.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/estimation/tracking_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"
#include "heliotrope/math/rotation.h"
#include "heliotrope/sim/parameters.h"

namespace heliotrope::sim {
namespace {

std::int64_t ToNanoseconds(double s) { return std::llround(s * 1e9); }

}  // namespace

Eigen::Quaterniond AttitudeFromSunAngles(double alpha, double phi, const Eigen::Matrix3d& R_BS,
                                         const Eigen::Vector3d& sun_N) {
  const Eigen::Vector3d sun_B = R_BS * SunFromAngles(alpha, phi);
  return Eigen::Quaterniond::FromTwoVectors(sun_B, sun_N.normalized()).normalized();
}

void ValidateScenario(const Scenario& s) {
  const auto fail = [](const char* field, double value, const std::string& allowed) {
    throw ParameterError(field, fmt::format("{}", value), allowed);
  };
  // The ranges of the parameter table (in SI, naming the member's path in the scenario);
  // times are counted in whole nanoseconds (std::int64_t): the table keeps them far from
  // its range (kMaxTimeS).
  CheckRanges(Group::kScenario, &s);
  CheckRanges(Group::kSuccess, &s.success, "success.");
  CheckRanges(Group::kControl, &s.control, "control.");
  CheckRanges(Group::kGyro, &s.gyro, "gyro.");
  const std::int64_t period_ns = ToNanoseconds(s.control.period_s);
  const std::int64_t step_ns = ToNanoseconds(s.step_s);
  if (step_ns <= 0 || period_ns % step_ns != 0 ||
      std::abs(static_cast<double>(step_ns) - s.step_s * 1e9) > 1e-3) {
    fail("step_s", s.step_s,
         fmt::format("a whole number of nanoseconds that divides the control period "
                     "(control.period_s = {} s)",
                     s.control.period_s));
  }
  const dynamics::ThrusterSet thrusters(s.thrusters);
  if (s.model_thrusters && s.model_thrusters->size() != s.thrusters.size()) {
    fail("model_thrusters", static_cast<double>(s.model_thrusters->size()),
         fmt::format("as many thrusters as the true set ({})", s.thrusters.size()));
  }
  if (!s.sensor_misalignment_rad.allFinite())
    fail("sensor_misalignment_deg", 0.0, "three finite angles");
  sensor::ValidateSensorErrors(s.sensor_errors);
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {+1, -1}) {
      if (thrusters.group_min_on_time(axis, sign) > s.control.period_s) {
        fail("thrusters.min_on_time_s", thrusters.group_min_on_time(axis, sign),
             fmt::format("at most the control period (control.period_s = {} s)",
                         s.control.period_s));
      }
    }
  }
}

namespace {

[[gnu::cold, gnu::noinline]] void StopAsDiverged(double t_s, const dynamics::BodyState& last,
                                                 const dynamics::BodyState& next, double step_s,
                                                 RunResult* result) {
  result->success = false;
  result->acquisition_time_s.reset();
  result->failure =
      next.q_NB.coeffs().allFinite() && next.w_NB_B.allFinite()
          ? fmt::format(
                "the body rate diverged in the cycle from t = {} s: |w| = {} deg/s turns more "
                "than 1 rad per integration step of {} s, beyond what the step resolves",
                t_s, RadToDeg(next.w_NB_B.norm()), step_s)
          : fmt::format("the state became non-finite in the cycle from t = {} s (|w| was {} deg/s)",
                        t_s, RadToDeg(last.w_NB_B.norm()));
}

}  // namespace

RunResult RunSimulation(const Scenario& scenario,
                        const std::function<void(const TraceRow&)>& trace) {
  ValidateScenario(scenario);
  const sensor::PyramidSensor sensor(scenario.sensor);
  const auto estimator =
      estimation::MakeEstimator(scenario.estimator_name, sensor, scenario.consistency_tolerance);
  std::optional<estimation::TrackingEstimator> tracker;
  if (scenario.estimator_name == "tracking")
    tracker.emplace(sensor, scenario.control.R_BS, scenario.consistency_tolerance);
  estimation::TrackingState track;
  std::optional<double> first_in_view_s;
  const dynamics::RigidBody body(scenario.inertia_kg_m2);
  const dynamics::ThrusterSet thrusters(scenario.thrusters);
  dynamics::ValidateGyroParams(scenario.gyro);
  const dynamics::RigidBody model_body(
      scenario.model_inertia_kg_m2.value_or(scenario.inertia_kg_m2));
  const dynamics::ThrusterSet model_thrusters(
      scenario.model_thrusters.value_or(scenario.thrusters));
  const control::CsoController controller(scenario.control, model_body, model_thrusters);
  const control::ControllerParams& cp = controller.params();
  const Eigen::Matrix3d R_SB = cp.R_BS.transpose();
  const Eigen::Vector3d sun_N = scenario.sun_N.normalized();
  // angle(sun_B, e_target) ≤ θ ⇔ cos ≥ cos θ, for unit vectors and θ ∈ (0, π].
  const double cos_success_angle = std::cos(scenario.success.angle_rad);

  const std::int64_t period_ns = ToNanoseconds(cp.period_s);
  const std::int64_t limit_ns = ToNanoseconds(scenario.time_limit_s);
  const std::int64_t window_ns = ToNanoseconds(scenario.success.window_s);
  const std::int64_t gyro_period_ns =
      std::max<std::int64_t>(1, ToNanoseconds(scenario.gyro.sample_period_s));

  Rng rng(scenario.seed);
  const bool ideal_sensor = sensor::IsIdeal(scenario.sensor_errors);
  // The sensor's true frame: the nominal mounting, turned by the misalignment.
  const double misalignment = scenario.sensor_misalignment_rad.norm();
  const Eigen::Matrix3d R_SB_true =
      (misalignment > 0.0
           ? Eigen::AngleAxisd(misalignment, scenario.sensor_misalignment_rad / misalignment)
                 .toRotationMatrix()
           : Eigen::Matrix3d::Identity())
          .transpose() *
      cp.R_BS.transpose();

  dynamics::BodyState x{scenario.q_NB.normalized(), scenario.w_NB_B};
  control::ControllerState cstate;
  dynamics::ThrusterTally tally;
  RunResult result;
  std::int64_t window_start = -1;  // [ns] start of the current success window; -1: none
  Eigen::Vector3d w_meas = Eigen::Vector3d::Zero();
  std::int64_t next_gyro_ns = 0;
  std::array<dynamics::Pulse, dynamics::kMaxPulses> pulses{};

  // Beyond 1 rad per step RK4 no longer follows the motion: the run has diverged.
  const double max_rate_sq = 1.0 / (scenario.step_s * scenario.step_s);
  std::int64_t t_ns = 0;
  for (;; t_ns += period_ns) {
    const Eigen::Vector3d sun_B = x.q_NB.conjugate() * sun_N;
    const Eigen::Vector3d sun_S = R_SB * sun_B;  // where the controller believes the sensor is
    sensor::Currents currents =
        sensor::MeasureCurrents(sensor, misalignment > 0.0 ? R_SB_true * sun_B : sun_S);
    if (!ideal_sensor) {
      const std::array<double, 4> z{rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
      currents = sensor::ApplySensorErrors(sensor, scenario.sensor_errors, currents, z);
    }
    if (t_ns >= next_gyro_ns) {
      const Eigen::Vector3d draw =
          dynamics::IsIdeal(scenario.gyro) ? Eigen::Vector3d::Zero() : rng.Normal3();
      w_meas = dynamics::MeasureRate(scenario.gyro, x.w_NB_B, draw);
      next_gyro_ns += gyro_period_ns;
    }
    const estimation::SunEstimate estimate =
        tracker ? tracker->Update(currents, w_meas, cp.period_s, &track)
                : estimator->Estimate(currents);
    const double t_s = static_cast<double>(t_ns) / 1e9;
    result.inconsistent_readings += estimate.status == estimation::EstimateStatus::kInconsistent;
    if (t_ns == 0) result.sun_in_view_at_start = estimate.ok();
    if (estimate.ok() && !first_in_view_s) first_in_view_s = t_s;
    // An estimate equal to the truth to 1e-15 (the exact cases, all of hold) adds no error:
    // skip its angles, which are most of a cycle's cost.
    if (estimate.ok() && (estimate.sun_S - sun_S).squaredNorm() > 1e-30) {
      const double alpha_true = OffBoresightAngle(sun_S);
      const double angle_err = AngleBetween(estimate.sun_S, sun_S);
      result.max_angle_err_rad = std::max(result.max_angle_err_rad, angle_err);
      if (t_s >= *first_in_view_s + 10.0) {
        result.max_angle_err_after_10s_rad =
            std::max(result.max_angle_err_after_10s_rad, angle_err);
      }
      result.max_alpha_err_rad =
          std::max(result.max_alpha_err_rad, std::abs(estimate.alpha() - alpha_true));
      if (alpha_true >= scenario.phi_err_min_alpha_rad) {
        result.max_phi_err_rad =
            std::max(result.max_phi_err_rad, std::abs(WrapPi(estimate.phi() - Azimuth(sun_S))));
      }
    }

    control::Mode mode = control::Mode::kRateDamping;
    int n_pulses = 0;
    if (scenario.control_enabled) {
      Eigen::Vector3d guide_S = estimate.sun_S;
      if (estimate.ok() && scenario.guard_estimate) {
        guide_S = control::SelectGuidanceVector(sensor, currents, estimate,
                                                scenario.consistency_tolerance)
                      .sun_S;
      }
      const control::ControlOutput out =
          controller.Step({.sun_valid = estimate.ok(), .sun_S = guide_S, .w_B = w_meas}, &cstate);
      mode = out.mode;
      n_pulses = controller.Pulses(out, pulses);
      if (result.modes.empty() || result.modes.back().mode != mode)
        result.modes.push_back({t_s, mode});
    }
    if (trace) {
      trace({.t_s = t_s,
             .alpha_true_rad = OffBoresightAngle(sun_S),
             .phi_true_rad = Azimuth(sun_S),
             .estimate_valid = estimate.ok(),
             .alpha_est_rad = estimate.alpha(),
             .phi_est_rad = estimate.phi(),
             .sun_B = sun_B,
             .w_B = x.w_NB_B,
             .q_NB = x.q_NB,
             .mode = mode,
             .lit = estimate.lit,
             .fuel_kg = tally.fuel_kg});
    }

    // Success: pointing and every rate component within bounds, without a break.
    const bool good = sun_B.dot(cp.e_target_B) >= cos_success_angle &&
                      x.w_NB_B.cwiseAbs().maxCoeff() <= scenario.success.rate_rad_s;
    if (!good) {
      window_start = -1;
    } else if (window_start < 0) {
      window_start = t_ns;
    }
    if (window_start >= 0 && t_ns - window_start >= window_ns && !result.success) {
      result.success = true;
      result.acquisition_time_s = static_cast<double>(window_start) / 1e9;
      if (scenario.stop_at_success) break;
    }
    if (t_ns + period_ns > limit_ns) break;

    const dynamics::BodyState next = dynamics::PropagateCycle(
        body, thrusters, x, std::span(pulses.data(), static_cast<std::size_t>(n_pulses)),
        cp.period_s, scenario.step_s, scenario.disturbance_B, &tally);
    // (A NaN rate fails the comparison; a non-finite attitude needs a non-finite rate.)
    if (!(next.w_NB_B.squaredNorm() <= max_rate_sq) || !std::isfinite(next.q_NB.w())) [[unlikely]] {
      // A huge torque: stop with the last state the step resolves, as a failure.
      StopAsDiverged(t_s, x, next, scenario.step_s, &result);
      break;
    }
    x = next;
  }
  result.sim_time_s = static_cast<double>(t_ns) / 1e9;
  result.fuel_kg = tally.fuel_kg;
  result.pulses = tally.pulses;
  result.impulse_n_s = tally.impulse_n_s;
  result.final_pointing_err_rad = AngleBetween(x.q_NB.conjugate() * sun_N, cp.e_target_B);
  result.final_rate_rad_s = x.w_NB_B.cwiseAbs().maxCoeff();
  return result;
}

}  // namespace heliotrope::sim

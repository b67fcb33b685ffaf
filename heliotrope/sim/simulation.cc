#include "heliotrope/sim/simulation.h"

#include <fmt/format.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/dynamics/gyro.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/rotation.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::sim {

Eigen::Quaterniond AttitudeFromSunAngles(double alpha, double phi, const Eigen::Matrix3d& R_BS,
                                         const Eigen::Vector3d& sun_N) {
  const Eigen::Vector3d sun_B = R_BS * SunFromAngles(alpha, phi);
  return Eigen::Quaterniond::FromTwoVectors(sun_B, sun_N.normalized()).normalized();
}

namespace {

// Every component's own validator, then the checks between components.
void ValidateComponents(const Scenario& s) {
  sensor::ValidatePyramidSensorParams(s.sensor);
  sensor::ValidateSensorMount(s.sensor_mount);
  if (!s.sensor_misalignment_rad.allFinite())
    throw ParameterError("sensor_misalignment_deg", "0", "three finite angles");
  sensor::ValidateSensorErrors(s.sensor_errors);
  estimation::ValidateEstimatorName(s.estimator_name);
  dynamics::ValidateGyroParams(s.gyro);
  control::ValidateControllerParams(s.control, s.sensor_mount);
  const dynamics::RigidBody body(s.inertia_kg_m2);
  if (s.model_inertia_kg_m2) const dynamics::RigidBody model_body(*s.model_inertia_kg_m2);
  const dynamics::ThrusterSet thrusters(s.thrusters);
  if (s.model_thrusters && s.model_thrusters->size() != s.thrusters.size()) {
    throw ParameterError("model_thrusters", fmt::format("{}", s.model_thrusters->size()),
                         fmt::format("as many thrusters as the true set ({})", s.thrusters.size()));
  }
  // The controller fires the groups of the set it believes in.
  const dynamics::ThrusterSet model_thrusters(s.model_thrusters.value_or(s.thrusters));
  for (const dynamics::ThrusterSet* set : {&thrusters, &model_thrusters}) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign : {+1, -1}) {
        if (set->group_min_on_time(axis, sign) > s.control.period_s) {
          throw ParameterError("min_on_time_s",
                               fmt::format("{}", set->group_min_on_time(axis, sign)),
                               fmt::format("at most the control period (control.period_s = {} s)",
                                           s.control.period_s));
        }
      }
    }
  }
}

}  // namespace

void ValidateScenario(const Scenario& s) {
  const auto fail = [](const char* field, double value, const std::string& allowed) {
    throw ParameterError(field, fmt::format("{}", value), allowed);
  };
  const auto fail_vector = [](const char* field, const Eigen::Vector3d& v, double scale,
                              const std::string& allowed) {
    throw ParameterError(
        field, fmt::format("[{}, {}, {}]", v.x() * scale, v.y() * scale, v.z() * scale), allowed);
  };
  const double deg = RadToDeg(1.0);
  // Times are counted in whole nanoseconds (std::int64_t): keep them far from its range.
  const std::string max_time = fmt::format("{:.0f}", kMaxTimeS);
  if (!std::isfinite(s.step_s) || !(s.step_s > 0.0))
    fail("step_s", s.step_s, "a finite step > 0 in s");
  if (!std::isfinite(s.time_limit_s) || !(s.time_limit_s > 0.0) || s.time_limit_s > kMaxTimeS)
    fail("time_limit_s", s.time_limit_s, "a finite time in s, 0 < time_limit_s <= " + max_time);
  if (!std::isfinite(s.control.period_s) || !(s.control.period_s > 0.0) ||
      s.control.period_s > kMaxTimeS) {
    fail("period_s", s.control.period_s, "a finite period in s, 0 < period_s <= " + max_time);
  }
  if (s.gyro.sample_period_s > kMaxTimeS) {
    fail("sample_period_s", s.gyro.sample_period_s,
         "a finite period in s, 0 < sample_period_s <= " + max_time);
  }
  const std::int64_t period_ns = ToNanoseconds(s.control.period_s);
  const std::int64_t step_ns = ToNanoseconds(s.step_s);
  if (step_ns <= 0 || period_ns % step_ns != 0 ||
      std::abs(static_cast<double>(step_ns) - s.step_s * 1e9) > 1e-3) {
    fail("step_s", s.step_s,
         fmt::format("a whole number of nanoseconds that divides the control period "
                     "(control.period_s = {} s)",
                     s.control.period_s));
  }
  if (!std::isfinite(s.success.angle_rad) || !(s.success.angle_rad > 0.0) ||
      s.success.angle_rad > kPi) {
    fail("angle_deg", s.success.angle_rad * deg, "a finite angle in deg, 0 < angle_deg <= 180");
  }
  if (!std::isfinite(s.success.rate_rad_s) || !(s.success.rate_rad_s > 0.0))
    fail("rate_deg_s", s.success.rate_rad_s * deg, "a finite rate > 0 in deg/s");
  if (!std::isfinite(s.success.window_s) || s.success.window_s < 0.0 ||
      s.success.window_s > kMaxTimeS) {
    fail("window_s", s.success.window_s, "a finite time in s, 0 <= window_s <= " + max_time);
  }
  if (!std::isfinite(s.phi_err_min_alpha_rad) || s.phi_err_min_alpha_rad < 0.0 ||
      s.phi_err_min_alpha_rad > kPi) {
    fail("phi_err_min_alpha_deg", s.phi_err_min_alpha_rad * deg,
         "a finite angle in deg, 0 <= phi_err_min_alpha_deg <= 180");
  }
  if (!s.w_NB_B.allFinite() || s.w_NB_B.cwiseAbs().maxCoeff() > kMaxRateRadS) {
    fail_vector(
        "initial_rate_deg_s", s.w_NB_B, deg,
        fmt::format("three finite rates in deg/s, each within +/- {:.0f}", kMaxRateRadS * deg));
  }
  if (!s.disturbance_B.allFinite())
    fail_vector("disturbance_n_m", s.disturbance_B, 1.0, "three finite torques in N·m");
  if (!TryNormalize(s.sun_N)) fail_vector("sun_n", s.sun_N, 1.0, "a non-zero finite direction");
  if (!std::isfinite(s.consistency_tolerance) || !(s.consistency_tolerance > 0.0)) {
    fail("consistency_tolerance", s.consistency_tolerance, "a finite fraction of I_max > 0");
  }
  ValidateComponents(s);
}

RunResult RunSimulation(const Scenario& scenario,
                        const std::function<void(const TraceRow&)>& trace) {
  SimulationRun run(BuildSpacecraftModel(scenario), trace);
  while (run.Step()) {
  }
  return run.Result();
}

}  // namespace heliotrope::sim

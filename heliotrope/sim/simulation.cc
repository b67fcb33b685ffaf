#include "heliotrope/sim/simulation.h"

#include <fmt/format.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/dynamics/gyro.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/rotation.h"
#include "heliotrope/sim/parameters.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::sim {

Eigen::Quaterniond AttitudeFromSunAngles(double alpha, double phi, const Eigen::Matrix3d& R_BS,
                                         const Eigen::Vector3d& sun_N) {
  const Eigen::Vector3d sun_B = R_BS * SunFromAngles(alpha, phi);
  return Eigen::Quaterniond::FromTwoVectors(sun_B, sun_N.normalized()).normalized();
}

namespace {

// Runs `validate`, naming a ParameterError's field by its path in the scenario (`prefix`
// + the member), as sim::FindPath knows it.
template <typename Fn>
void Named(std::string_view prefix, const Fn& validate) {
  try {
    validate();
  } catch (const ParameterError& error) {
    throw ParameterError(std::string(prefix) + error.field(), error.value(), error.allowed());
  }
}

// The checks between the true and the believed thrusters, and the control period.
void ValidateThrusters(const Scenario& s) {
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
          throw ParameterError("thrusters.min_on_time_s",
                               fmt::format("{}", set->group_min_on_time(axis, sign)),
                               fmt::format("at most the control period (control.period_s = {} s)",
                                           s.control.period_s));
        }
      }
    }
  }
}

// Each fault against the components there are, named by its place: "faults[2].index".
void ValidateFaults(const Scenario& s) {
  for (std::size_t i = 0; i < s.faults.size(); ++i) {
    try {
      fault::ValidateFault(s.faults[i], static_cast<int>(s.thrusters.size()), kMaxTimeS);
    } catch (const ParameterError& error) {
      throw ParameterError(fmt::format("faults[{}].{}", i + 1, error.field()), error.value(),
                           error.allowed());
    }
  }
}

// Every component's own validator, then the checks between components.
void ValidateComponents(const Scenario& s) {
  Named("sensor.", [&] { sensor::ValidatePyramidSensorParams(s.sensor); });
  Named("sensor_mount.", [&] { sensor::ValidateSensorMount(s.sensor_mount); });
  if (!s.sensor_misalignment_rad.allFinite())
    throw ParameterError("sensor_misalignment_rad", "0", "three finite angles");
  sensor::ValidateSensorErrors(s.sensor_errors);
  try {
    estimation::ValidateEstimatorName(s.estimator_name);
  } catch (const ParameterError& error) {
    throw ParameterError("estimator_name", error.value(), error.allowed());
  }
  Named("gyro.", [&] { dynamics::ValidateGyroParams(s.gyro); });
  Named("control.", [&] { control::ValidateControllerParams(s.control, s.sensor_mount); });
  const dynamics::RigidBody body(s.inertia_kg_m2);
  if (s.model_inertia_kg_m2) const dynamics::RigidBody model_body(*s.model_inertia_kg_m2);
  ValidateThrusters(s);
  ValidateFaults(s);
  fault::ValidateFdirParams(s.fdir, s.control.period_s, s.gyro.sample_period_s);
}

}  // namespace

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
  environment::ValidateOrbitParams(s.orbit);  // names its fields "orbit.<member>"
  CheckRanges(Group::kAlbedo, &s.albedo, "albedo.");
  const std::int64_t period_ns = ToNanoseconds(s.control.period_s);
  const std::int64_t step_ns = ToNanoseconds(s.step_s);
  if (step_ns <= 0 || period_ns % step_ns != 0 ||
      std::abs(static_cast<double>(step_ns) - s.step_s * 1e9) > 1e-3) {
    fail("step_s", s.step_s,
         fmt::format("a whole number of nanoseconds that divides the control period "
                     "(control.period_s = {} s)",
                     s.control.period_s));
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

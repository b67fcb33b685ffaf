#include "heliotrope/sim/spacecraft_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "heliotrope/dynamics/gyro.h"
#include "heliotrope/environment/albedo.h"
#include "heliotrope/environment/orbit.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/sensor/sensor_errors.h"

namespace heliotrope::sim {
namespace {

const Scenario& Validated(const Scenario& scenario) {
  ValidateScenario(scenario);
  return scenario;
}

// Validates the scenario, its orbit with it (ValidateScenario calls ValidateOrbitParams),
// then builds the orbit's environment without checking the orbit a second time.
std::shared_ptr<const environment::Environment> ValidatedEnvironment(const Scenario& s) {
  ValidateScenario(s);
  return environment::MakeEnvironmentUnchecked(s.orbit, s.time_limit_s);
}

// B to the sensor's true frame: the nominal mounting, turned by the misalignment.
Eigen::Matrix3d TrueSensorFrame(const Scenario& s) {
  const double misalignment = s.sensor_misalignment_rad.norm();
  return (misalignment > 0.0
              ? Eigen::AngleAxisd(misalignment, s.sensor_misalignment_rad / misalignment)
                    .toRotationMatrix()
              : Eigen::Matrix3d::Identity())
             .transpose() *
         s.sensor_mount.R_BS.transpose();
}

control::CsoController MakeController(const Scenario& s) {
  // What the controller believes: the model inertia and thrusters, else the truth.
  const dynamics::RigidBody model_body(s.model_inertia_kg_m2.value_or(s.inertia_kg_m2));
  return control::CsoController(s.control, s.sensor_mount, model_body,
                                dynamics::ThrusterSet(s.model_thrusters.value_or(s.thrusters)));
}

// The Sun in N at t = 0: the environment's, else the scenario's fixed one.
Eigen::Vector3d SunAtStart(const Scenario& s, const environment::Environment* environment) {
  return environment != nullptr ? environment->At(0.0).sun_N.normalized() : s.sun_N.normalized();
}

}  // namespace

std::int64_t ToNanoseconds(double s) { return std::llround(s * 1e9); }

SpacecraftModel::SpacecraftModel(const Scenario& s)
    : SpacecraftModel(ScenarioValidated{}, s, ValidatedEnvironment(s)) {}

SpacecraftModel::SpacecraftModel(const Scenario& s,
                                 std::shared_ptr<const environment::Environment> environment_in)
    : SpacecraftModel(ScenarioValidated{}, Validated(s), std::move(environment_in)) {}

SpacecraftModel::SpacecraftModel(ScenarioValidated /*tag*/, const Scenario& s,
                                 std::shared_ptr<const environment::Environment> environment_in)
    : scenario(s),
      sensor(s.sensor),
      R_BS(s.sensor_mount.R_BS),
      R_SB(R_BS.transpose()),
      misaligned(s.sensor_misalignment_rad.norm() > 0.0),
      R_SB_true(TrueSensorFrame(s)),
      ideal_sensor(sensor::IsIdeal(s.sensor_errors)),
      ideal_gyro(dynamics::IsIdeal(s.gyro)),
      faults(fault::Summarize(s.faults)),
      estimator(estimation::MakeEstimator(s.estimator_name, sensor, s.consistency_tolerance,
                                          s.coast_max_s)),
      controller(MakeController(s)),
      isolator(sensor, s.consistency_tolerance),
      body(s.inertia_kg_m2),
      thrusters(s.thrusters),
      sun_N(SunAtStart(s, environment_in.get())),
      environment(std::move(environment_in)),
      albedo(environment != nullptr && s.albedo.enabled &&
             (s.albedo.moon > 0.0 || s.albedo.earth > 0.0)),
      fsw_dark_threshold(s.albedo.fsw_dark_threshold * s.sensor.i_max),
      period_ns(ToNanoseconds(s.control.period_s)),
      limit_ns(ToNanoseconds(s.time_limit_s)),
      window_ns(ToNanoseconds(s.success.window_s)),
      gyro_period_ns(std::max<std::int64_t>(1, ToNanoseconds(s.gyro.sample_period_s))),
      // angle(sun_B, e_target) ≤ θ ⇔ cos ≥ cos θ, for unit vectors and θ ∈ (0, π].
      cos_success_angle(std::cos(s.success.angle_rad)),
      max_rate_sq(1.0 / (s.step_s * s.step_s)) {
  const environment::Body central = environment::CentralBody(s.orbit);
  if (albedo && s.orbit.eccentricity == 0.0 && central != environment::Body::kNone) {
    albedo_table = environment::SharedReflectedLightTable(
        sensor, environment::BodyRadiusKm(central) / s.orbit.semi_major_axis_km);
  }
  fdir.params = s.fdir;
  fdir.thrusters = &controller.thrusters();
  fdir.inertia_kg_m2 = s.model_inertia_kg_m2.value_or(s.inertia_kg_m2);
  fdir.R_BS = R_BS;
  fdir.period_s = s.control.period_s;
  fdir.gyro_period_s = s.gyro.sample_period_s;
  fdir.isolator = &isolator;
  fdir.sensor = &sensor;
  fdir.estimator_fits_model = s.estimator_name == "model" || s.estimator_name == "tracking";
  fdir.Derive();
}

std::shared_ptr<const SpacecraftModel> BuildSpacecraftModel(const Scenario& scenario) {
  return std::make_shared<const SpacecraftModel>(scenario);
}

std::shared_ptr<const SpacecraftModel> BuildSpacecraftModel(
    const Scenario& scenario, std::shared_ptr<const environment::Environment> environment) {
  return std::make_shared<const SpacecraftModel>(scenario, std::move(environment));
}

}  // namespace heliotrope::sim

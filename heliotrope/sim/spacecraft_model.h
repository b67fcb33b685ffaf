#pragma once
/// The spacecraft of one scenario, built once: the sensor with its mount (and true, misaligned
/// frame), the estimator, the guard setting, the controller, the thrusters and the body, and
/// the run's fixed times. Immutable after construction, so one model serves any number of
/// runs on any number of threads (each run keeps its own state, run.h).

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "heliotrope/control/controller.h"
#include "heliotrope/dynamics/rigid_body.h"
#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/estimation/cell_isolation.h"
#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/fault/fdir.h"
#include "heliotrope/environment/albedo.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::sim {

struct SpacecraftModel {
  /// Validates the scenario (ValidateScenario, throws ParameterError) and builds every part,
  /// with the environment of the scenario's orbit (none for central body "none").
  explicit SpacecraftModel(const Scenario& scenario);
  /// The same with an explicit environment (nullptr: the fixed Sun at scenario.sun_N), which
  /// replaces the scenario's orbit: a test's scripted eclipse, say.
  SpacecraftModel(const Scenario& scenario,
                  std::shared_ptr<const environment::Environment> environment);
  SpacecraftModel(const SpacecraftModel&) = delete;
  SpacecraftModel& operator=(const SpacecraftModel&) = delete;

  Scenario scenario;  ///< the inputs it was built from (validated)

  // The sensor.
  sensor::PyramidSensor sensor;
  Eigen::Matrix3d R_BS;       ///< [-] the nominal mount, S to B (what the software believes)
  Eigen::Matrix3d R_SB;       ///< [-] its transpose
  bool misaligned;            ///< the true frame differs from the nominal one
  Eigen::Matrix3d R_SB_true;  ///< [-] B to the sensor's true frame (nominal turned by the
                              ///< misalignment)
  bool ideal_sensor;          ///< no sensor errors: no noise draws
  bool ideal_gyro;            ///< no gyro errors: no noise draws
  fault::FaultSummary faults;  ///< which components the scenario's faults touch

  // The flight software.
  std::shared_ptr<const estimation::SunEstimator> estimator;
  control::CsoController controller;  ///< gains and couples from the model body and thrusters
  estimation::CellIsolator isolator;  ///< the FDIR's, at the consistency tolerance
  fault::FdirModel fdir;  ///< what the FDIR knows (it points into this model: not copyable)

  // The plant.
  dynamics::RigidBody body;         ///< the true body
  dynamics::ThrusterSet thrusters;  ///< the true thrusters
  Eigen::Vector3d sun_N;            ///< [-] unit: the Sun in N (at t = 0 with an environment)
  /// The orbit's environment (the moving, distant, eclipsed Sun); nullptr for central body
  /// "none", when the Sun is fixed at sun_N, 1 AU away and never hidden.
  std::shared_ptr<const environment::Environment> environment;
  /// The cells see the Moon's and the Earth's reflected light: an environment, albedo.enabled
  /// and a reflectance above 0
  bool albedo;
  /// For a circular orbit: the central body's reflected light where fully lit or with the Sun
  /// near the boresight, tabulated at the orbit's R/a (environment::SharedReflectedLightTable);
  /// nullptr otherwise
  std::shared_ptr<const environment::ReflectedLightTable> albedo_table;
  double fsw_dark_threshold;  ///< [current unit] albedo.fsw_dark_threshold × I_max

  // The run's fixed quantities.
  std::int64_t period_ns;       ///< [ns] control period
  std::int64_t limit_ns;        ///< [ns] time limit
  std::int64_t window_ns;       ///< [ns] success window
  std::int64_t gyro_period_ns;  ///< [ns] gyro sample period, at least 1
  double cos_success_angle;     ///< cos of the success angle
  double max_rate_sq;           ///< [rad²/s²] beyond (1 rad per step)² the run has diverged

 private:
  // The public constructors validate the scenario once (its orbit with it) and delegate here.
  struct ScenarioValidated {};
  SpacecraftModel(ScenarioValidated tag, const Scenario& scenario,
                  std::shared_ptr<const environment::Environment> environment);
};

/// The model shared: what a campaign or several threads hand to each run.
std::shared_ptr<const SpacecraftModel> BuildSpacecraftModel(const Scenario& scenario);
/// The same with an explicit environment (SpacecraftModel's second constructor).
std::shared_ptr<const SpacecraftModel> BuildSpacecraftModel(
    const Scenario& scenario, std::shared_ptr<const environment::Environment> environment);

/// [ns] `s` seconds to the nearest nanosecond.
std::int64_t ToNanoseconds(double s);

}  // namespace heliotrope::sim

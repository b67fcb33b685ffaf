#pragma once
/// One simulated run of the CSO mode (docs/specification.md §4-5): sensor → estimator → controller
/// → thrusters → rigid body, from the initial state to success or the time limit.
///
/// RunSimulation is the simple entry point. Underneath, the run is composed
/// (docs/control.md, "How the loop is composed"): an immutable SpacecraftModel built once from
/// the scenario (spacecraft_model.h), a SimulationRun holding the run's state that steps one
/// control cycle at a time through its stages and observers (run.h).
///
/// Time runs in integer nanoseconds: the control period is an integer multiple of the
/// integration step; pulses are integrated with exact edges (dynamics::PropagateCycle).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "heliotrope/control/controller.h"
#include "heliotrope/dynamics/gyro.h"
#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/environment/albedo.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/fault/fault.h"
#include "heliotrope/fault/fdir.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sensor/sensor_errors.h"
#include "heliotrope/sensor/sensor_mount.h"

namespace heliotrope::sim {

/// [s] The longest time a scenario may give (time limit, success window, control and gyro
/// periods): 1e7 s, 116 days. Time runs in std::int64_t nanoseconds, which end at 9.2e9 s.
inline constexpr double kMaxTimeS = 1e7;

/// [rad/s] The largest initial body rate per axis: one turn per second (360 deg/s), a tenth
/// of a turn per default 0.1 s step; beyond it the run says nothing about a spacecraft.
inline constexpr double kMaxRateRadS = kTwoPi;

/// docs/specification.md §5's success: the true angle between e_target and the Sun ≤ angle and
/// every body rate component ≤ rate, without a break for `window_s`.
struct SuccessCriteria {
  double angle_rad = 0.03490658503988659;    ///< [rad] 2°
  double rate_rad_s = 8.726646259971648e-4;  ///< [rad/s] 0.05°/s per axis
  double window_s = 100.0;                   ///< [s]
};

/// The default thruster layout (dynamics::CouplesLayout) that the [thrusters] keys describe.
struct CouplesParams {
  double thrust_n = 5.0;         ///< [N] thrust of each thruster
  double lever_arm_m = 1.0;      ///< [m] lever arm of each couple's thrusters
  double min_on_time_s = 0.02;   ///< [s] shortest pulse
  double isp_s = 220.0;          ///< [s] specific impulse
};

/// Where the Sun is first seen in the sensor frame, from which the initial attitude follows
/// (AttitudeFromSunAngles); the default is the test turn of `heliotrope simulate`.
struct InitialSunAngles {
  double alpha_rad = DegToRad(85.0);  ///< [rad] off-boresight angle
  double phi_rad = DegToRad(30.0);    ///< [rad] azimuth from +Y towards +Z
};

/// The attitude at which the Sun (sun_N) is seen at off-boresight α and azimuth φ in S,
/// for the mounting R_BS: the smallest rotation taking the Sun's body direction to sun_N.
Eigen::Quaterniond AttitudeFromSunAngles(double alpha, double phi, const Eigen::Matrix3d& R_BS,
                                         const Eigen::Vector3d& sun_N);

/// The couples layout of `couples`.
inline std::vector<dynamics::Thruster> CouplesThrusters(const CouplesParams& couples) {
  return dynamics::CouplesLayout(couples.thrust_n, couples.lever_arm_m, couples.min_on_time_s,
                                 couples.isp_s);
}

/// The default scenario is the test turn of `heliotrope simulate`, field by field the
/// configuration's defaults (the table of heliotrope/sim/parameters.cc).
struct Scenario {
  sensor::PyramidSensorParams sensor = sensor::DefaultPyramidSensorParams();
  sensor::SensorErrors sensor_errors;  ///< beyond the paper; default ideal
  sensor::SensorMount sensor_mount;    ///< the nominal mounting R_BS (config key sensor.r_bs)
  Eigen::Vector3d sensor_misalignment_rad =
      Eigen::Vector3d::Zero();           ///< [rad] rotation vector
                                         ///< of the true sensor frame from the nominal one
  std::string estimator_name = "tracking";  ///< estimation::MakeEstimator's name
  /// [s] the tracking estimator's longest coast without a reading (an eclipse;
  /// estimation::kDefaultCoastMaxS)
  double coast_max_s = 3600.0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Vector3d(700.0, 650.0, 550.0).asDiagonal();
  std::vector<dynamics::Thruster> thrusters = CouplesThrusters(CouplesParams{});
  /// What the controller believes (gains, couple torques); when unset, the truth above.
  std::optional<Eigen::Matrix3d> model_inertia_kg_m2;
  std::optional<std::vector<dynamics::Thruster>> model_thrusters;
  dynamics::GyroParams gyro;
  control::ControllerParams control;
  bool control_enabled = true;  ///< false: a torque-free body
  bool guard_estimate = true;   ///< steer by estimation::GuardEstimate
  /// [-] relative to I_max: the largest ModelResidual of a reading that fits, for the guard and
  /// for the estimators that fit the model (beyond it they call the reading inconsistent)
  double consistency_tolerance = 1e-3;
  /// The orbit and epoch; central_body "none" (the default): no orbit, the Sun fixed at sun_N
  environment::OrbitParams orbit;
  /// The Moon's and the Earth's reflected light on the cells (docs/albedo.md), with an orbit
  environment::AlbedoParams albedo;
  Eigen::Vector3d sun_N = Eigen::Vector3d::UnitX();  ///< [-] Sun direction in N (fixed; with
                                                     ///< an orbit, the ephemeris' at t = 0)
  Eigen::Quaterniond q_NB = AttitudeFromSunAngles(  ///< initial attitude
      InitialSunAngles{}.alpha_rad, InitialSunAngles{}.phi_rad, sensor_mount.R_BS, sun_N);
  Eigen::Vector3d w_NB_B{DegToRad(0.05), DegToRad(-0.03),
                         DegToRad(0.02)};                   ///< [rad/s] initial body rate
  Eigen::Vector3d disturbance_B = Eigen::Vector3d::Zero();   ///< [N·m] constant disturbance
  double step_s = 0.1;           ///< [s] integration step; divides the control period
  double time_limit_s = 3600.0;  ///< [s]
  SuccessCriteria success;
  bool stop_at_success = true;  ///< end the run when the success window completes
  double phi_err_min_alpha_rad = 0.08726646259971647;  ///< [rad] φ errors count from α = 5°
  std::uint64_t seed = 1;                              ///< the run's random generator (gyro noise)
  /// Injected faults (docs/faults.md), in the order they act; none by default
  std::vector<fault::Fault> faults;
  /// The flight software's fault detection, isolation and recovery (docs/faults.md)
  fault::FdirParams fdir;
};

/// One control cycle as the trace records it, at the cycle's start.
struct TraceRow {
  double t_s;
  double alpha_true_rad, phi_true_rad;  ///< the true Sun in S
  bool estimate_valid;
  double alpha_est_rad, phi_est_rad;  ///< the estimate (when valid)
  Eigen::Vector3d sun_B;              ///< the true Sun in B
  Eigen::Vector3d w_B;                ///< [rad/s] true body rate
  Eigen::Quaterniond q_NB;
  control::Mode mode;
  int lit;
  double fuel_kg;             ///< [kg] used so far
  double sun_fraction = 1.0;  ///< [-] visible fraction of the solar disc (1 without an environment)
  /// The FDIR's state (fault::FdirStateText writes it): its flags, the excluded cell, the
  /// closed valves and the thruster under a valve test (-1 none)
  std::uint16_t fdir_flags = 0;
  int fdir_excluded_face = -1;
  std::uint32_t fdir_closed = 0;
  int fdir_testing = -1;
  /// [× I_max] the currents of sunlight reflected by the Moon and the Earth, included in what
  /// the cells read (0 without an orbit or with albedo.enabled false)
  std::array<double, 4> albedo{0.0, 0.0, 0.0, 0.0};
  /// [× I_max] what cells 1..4 read (before the flight software rescales them)
  std::array<double, 4> currents{0.0, 0.0, 0.0, 0.0};
  /// The thrusters that fire in this cycle: bit k for thruster k (after the injected faults
  /// and the closed valves)
  std::uint32_t thrusters_on = 0;
  /// [-] unit: the Moon's and the Earth's centres seen from the spacecraft, in B, and
  /// [rad] their discs' angular radii; zero where the environment does not know the body
  /// (no orbit, or a scripted one)
  Eigen::Vector3d moon_B = Eigen::Vector3d::Zero(), earth_B = Eigen::Vector3d::Zero();
  double moon_radius_rad = 0.0, earth_radius_rad = 0.0;
};

struct ModeChange {
  double t_s;
  control::Mode mode;
};

struct RunResult {
  bool success = false;
  /// [s] start of the success window, counted from sun_first_visible_s (docs/specification.md §5)
  std::optional<double> acquisition_time_s;
  double fuel_kg = 0.0;
  long pulses = 0;
  double impulse_n_s = 0.0;
  bool sun_in_view_at_start = false;
  double max_alpha_err_rad = 0.0;  ///< over cycles with an estimate
  double max_phi_err_rad = 0.0;    ///< over cycles with an estimate and α ≥ phi_err_min_alpha
  double max_angle_err_rad = 0.0;  ///< angle between estimate and truth, over cycles with one
  double max_angle_err_after_10s_rad = 0.0;  ///< the same from 10 s after the Sun is first seen
  double final_pointing_err_rad = 0.0;       ///< angle between e_target and the true Sun at the end
  /// [-] unit: the Sun in N at t = 0 (the environment's, else the fixed one); unset in a
  /// result that no run made
  std::optional<Eigen::Vector3d> initial_sun_N;
  double final_rate_rad_s = 0.0;             ///< largest |ω_i| at the end
  double sim_time_s = 0.0;
  /// Control cycles whose reading the estimator found inconsistent (no direction fits it):
  /// neither the estimate's statistics nor the controller used them (always 0 for the
  /// estimators that do not fit the model, paper and wls)
  long inconsistent_readings = 0;
  std::vector<ModeChange> modes;  ///< every mode change, the first at t = 0
  // The Sun's visibility (an environment's eclipses; without one the Sun is always in full
  // sunlight: 0, 0, none, false).
  double eclipse_s = 0.0;  ///< [s] control cycles with a visible fraction < 1, times the period
  bool eclipse_at_start = false;  ///< the visible fraction at t = 0 is < 1
  /// [s] the first cycle with a visible fraction > 0; unset if the Sun never shows
  std::optional<double> sun_first_visible_s = 0.0;
  /// [s] after the first success, for each exit from an eclipse to full sunlight (with
  /// sim.stop_at_success = false): the time from the exit to the start of the next complete
  /// success window, in order
  std::vector<double> reacquisitions_after_eclipse_s;
  /// [s] the largest of them; unset when no eclipse ends after the first success
  std::optional<double> max_reacquisition_after_eclipse_s;
  /// an eclipse ended after the first success and no success window completed after it
  /// before the run ended (it is not in reacquisitions_after_eclipse_s)
  bool reacquisition_incomplete = false;
  /// [× I_max] the largest current of reflected sunlight (docs/albedo.md) on any cell in any
  /// cycle; 0 without an orbit or with albedo.enabled false
  double max_albedo_current = 0.0;
  /// What the FDIR decided, in order (fault::FdirEvent): a component suspected, when, and
  /// whether it was isolated; empty when nothing was ever detected
  std::vector<fault::FdirEvent> fdir_events;
  /// Empty, or why the run stopped early as a failure: the state stopped being finite, or
  /// the body rate exceeded 1 rad per integration step (a torque far beyond the thrusters':
  /// RK4 no longer follows it). The final figures are those of the last good state.
  std::string failure;
};

/// Throws ParameterError for parameters that cannot run, before anything is simulated: the
/// ranges of sim::Parameters(), checked in SI and naming the member's path in the scenario
/// ("step_s", "success.angle_rad", "control.period_s"); every component's validator (sensor,
/// mount, sensor errors, estimator, gyro, body and model body, thrusters and model thrusters,
/// controller) and the cross-checks between them. A scenario that passes runs without a
/// ParameterError.
void ValidateScenario(const Scenario& scenario);

/// Runs the scenario; `trace` (optional) receives every cycle's row. Deterministic: the same
/// scenario gives the same result and trace, bit for bit.
RunResult RunSimulation(const Scenario& scenario,
                        const std::function<void(const TraceRow&)>& trace = {});

}  // namespace heliotrope::sim

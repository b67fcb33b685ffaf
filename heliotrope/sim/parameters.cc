#include "heliotrope/sim/parameters.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <type_traits>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::sim {
namespace {

// ---- Building a row ----------------------------------------------------------------------

template <typename>
struct MemberTraits;
template <typename S, typename T>
struct MemberTraits<T S::*> {
  using Struct = S;
  using Type = T;
};

template <typename S>
constexpr Group GroupOf() {
  if constexpr (std::is_same_v<S, sensor::PyramidSensorParams>) return Group::kSensor;
  if constexpr (std::is_same_v<S, sensor::SensorMount>) return Group::kMount;
  if constexpr (std::is_same_v<S, Scenario>) return Group::kScenario;
  if constexpr (std::is_same_v<S, InitialSunAngles>) return Group::kInitial;
  if constexpr (std::is_same_v<S, CouplesParams>) return Group::kCouples;
  if constexpr (std::is_same_v<S, dynamics::GyroParams>) return Group::kGyro;
  if constexpr (std::is_same_v<S, control::ControllerParams>) return Group::kControl;
  if constexpr (std::is_same_v<S, SuccessCriteria>) return Group::kSuccess;
  if constexpr (std::is_same_v<S, campaign::DispersionParams>) return Group::kDispersion;
  if constexpr (std::is_same_v<S, CampaignParams>) return Group::kCampaign;
  if constexpr (std::is_same_v<S, environment::OrbitParams>) return Group::kOrbit;
  if constexpr (std::is_same_v<S, fault::FdirParams>) return Group::kFdir;
  if constexpr (std::is_same_v<S, environment::AlbedoParams>) return Group::kAlbedo;
}

template <typename T>
constexpr Kind KindOf() {
  if constexpr (std::is_same_v<T, double>) return Kind::kNumber;
  if constexpr (std::is_same_v<T, int>) return Kind::kInt;
  if constexpr (std::is_same_v<T, long>) return Kind::kLong;
  if constexpr (std::is_same_v<T, std::uint64_t>) return Kind::kUint64;
  if constexpr (std::is_same_v<T, bool>) return Kind::kBool;
  if constexpr (std::is_same_v<T, std::string>) return Kind::kString;
  if constexpr (std::is_same_v<T, std::vector<std::string>>) return Kind::kStrings;
  if constexpr (std::is_same_v<T, Eigen::Vector3d>) return Kind::kVector3;
  if constexpr (std::is_same_v<T, Eigen::Matrix3d>) return Kind::kMatrix3;
}

template <auto M>
void* Access(void* object) {
  using S = typename MemberTraits<decltype(M)>::Struct;
  return &(static_cast<S*>(object)->*M);
}

// The row of member `M`, whose group and kind follow from its struct and type.
template <auto M>
Parameter P(std::string_view key, std::string_view field, Unit unit, Range range,
            std::string_view doc, std::string_view rule = "") {
  using Traits = MemberTraits<decltype(M)>;
  return {key,
          field,
          GroupOf<typename Traits::Struct>(),
          KindOf<typename Traits::Type>(),
          unit,
          range,
          doc,
          rule,
          &Access<M>};
}

// A vector that only gives a direction.
template <auto M>
Parameter Dir(std::string_view key, std::string_view field, std::string_view doc) {
  Parameter p = P<M>(key, field, Unit{"-", "-", 1.0}, Range{}, doc);
  p.kind = Kind::kDirection;
  return p;
}

constexpr double kInf = std::numeric_limits<double>::infinity();
// [s] 100 years: the epoch offset keeps the run within the ephemeris' years 1900..2100.
constexpr double kMaxOrbitOffsetS = 100.0 * 365.25 * 86400.0;
constexpr double kDeg = DegToRad(1.0);
constexpr Unit kNone{"-", "-", 1.0};
constexpr Unit kDegU{"deg", "rad", kDeg};
constexpr Unit kDegS{"deg/s", "rad/s", kDeg};
constexpr Unit kDegH{"deg/h", "rad/s", kDeg / 3600.0};
constexpr Unit kDegSqrtH{"deg/sqrt(h)", "rad/sqrt(s)", kDeg / 60.0};
constexpr Unit kSec{"s", "s", 1.0};
constexpr Unit kDays{"days", "s", 86400.0};
constexpr Unit kRadS{"rad/s", "rad/s", 1.0};
constexpr Unit kImax{"x I_max", "x I_max", 1.0};

constexpr Range Any() { return {}; }
constexpr Range Positive(double max = kInf, bool max_open = false) {
  return {0.0, max, true, max_open};
}
constexpr Range NonNegative(double max = kInf, bool max_open = false) {
  return {0.0, max, false, max_open};
}
constexpr Range Between(double min, double max) { return {min, max, false, false}; }
constexpr Range Integers(std::int64_t min, std::int64_t max) {
  return {-kInf, kInf, false, false, min, max};
}

using campaign::DispersionParams;
using control::ControllerParams;
using dynamics::GyroParams;
using sensor::PyramidSensorParams;
using S = Scenario;

std::vector<Parameter> SensorAndInitialRows() {
  return {
      P<&PyramidSensorParams::beta>(
          "sensor.beta_deg", "beta", kDegU, Positive(90.0, true), "tilt of each face to the base "
          "plane.\nDefault arctan(sqrt 6), which puts the paper's alpha_gr at 60 deg"),
      P<&PyramidSensorParams::alpha_m>("sensor.alpha_m_deg", "alpha_m", kDegU, Positive(90.0, true),
                                       "largest off-boresight angle at which no cell is shaded "
                                       "by the baffle"),
      P<&PyramidSensorParams::eps_pr>("sensor.eps_pr_deg", "eps_pr", kDegU, Positive(90.0),
                                      "incidence angle from which a cell gives no current (total "
                                      "reflection)"),
      P<&PyramidSensorParams::i_max>("sensor.i_max", "i_max", Unit{"current unit, e.g. mA",
                                     "current unit", 1.0}, Positive(),
                                     "current of a fully lit cell at normal incidence"),
      // The sensor mount (Scenario::sensor_mount), in the [sensor] table.
      P<&sensor::SensorMount::R_BS>("sensor.r_bs", "R_BS", kNone, Any(),
                                 "sensor-to-body rotation R_BS, row by row (eq. 7); a proper "
                                 "rotation. SF +X is BF -Z"),
      P<&S::estimator_name>(
          "estimator.name", "estimator_name", kNone, Any(),
          "Sun-direction recovery: \"tracking\" (gyro-aided, the best we measured: "
          "docs/estimators.md),\n\"model\" (inverts the full sensor model: shading, cut-off, "
          "dark faces; one reading at a\ntime), \"wls\" (weighted least squares baseline) or "
          "\"paper\" (docs/specification.md section 3, the paper's)"),
      P<&S::coast_max_s>("estimator.coast_max_s", "coast_max_s", kSec, Positive(kMaxTimeS),
                         "tracking: the longest time the track coasts on the gyro with no "
                         "reading while it says the Sun\nis where every face would be lit (an "
                         "eclipse); default longer than the longest lunar eclipse\nat 100 km "
                         "(~48 min)"),
      P<&InitialSunAngles::alpha_rad>("initial.sun_alpha_deg", "alpha_rad", kDegU,
                                      Between(0.0, 180.0),
                                      "where the Sun is first seen in the sensor frame: "
                                      "off-boresight angle"),
      P<&InitialSunAngles::phi_rad>("initial.sun_phi_deg", "phi_rad", kDegU, Any(),
                                    "... and its azimuth from +Y towards +Z"),
      P<&S::w_NB_B>("initial.rate_deg_s", "w_NB_B", kDegS, Between(-360.0, 360.0),
                    "initial body rate, body frame (x, y, z)"),
      {"initial.attitude", "q_NB", Group::kScenario, Kind::kAttitude, kNone, Any(),
       "initial attitude q_NB as (w, x, y, z), instead of the two Sun angles; [] to use the "
       "angles.\nFour finite numbers, not all zero (normalised)", "", nullptr},
  };
}

std::vector<Parameter> BodyRows() {
  return {
      P<&S::inertia_kg_m2>("spacecraft.inertia_kg_m2", "inertia_kg_m2",
                           Unit{"kg m^2", "kg m^2", 1.0}, Any(),
                           "inertia tensor in the body frame, row by row; symmetric, positive "
                           "definite.\nOurs: Luna-25's inertia is not published (launch mass "
                           "1,750 kg)"),
      Dir<&S::sun_N>("spacecraft.sun_n", "sun_N",
                     "the Sun direction in the inertial frame (fixed; normalised)"),
      P<&S::disturbance_B>("spacecraft.disturbance_n_m", "disturbance_B",
                           Unit{"N m", "N m", 1.0}, Any(),
                           "constant disturbance torque, body frame"),
      P<&CouplesParams::thrust_n>("thrusters.thrust_n", "thrust_n", Unit{"N", "N", 1.0},
                                  Positive(dynamics::kMaxThrustN), "thrust of each thruster"),
      P<&CouplesParams::lever_arm_m>("thrusters.lever_arm_m", "lever_arm_m", Unit{"m", "m", 1.0},
                                     Positive(dynamics::kMaxThrusterPositionM),
                                     "lever arm of each couple's thrusters (a couple gives 2 * "
                                     "thrust * arm)"),
      P<&CouplesParams::min_on_time_s>("thrusters.min_on_time_s", "min_on_time_s", kSec,
                                       NonNegative(), "minimum on-time (shortest pulse)",
                                       "at most control.period_s"),
      P<&CouplesParams::isp_s>("thrusters.isp_s", "isp_s", kSec, Positive(),
                               "specific impulse, for fuel = impulse / (Isp g0)"),
      {"thrusters.custom", "thrusters", Group::kScenario, Kind::kThrusters, kNone, Any(),
       "Instead of the couples: a list of up to 24 thrusters, each\n[x_m, y_m, z_m, dir_x, "
       "dir_y, dir_z, thrust_n, min_on_time_s, isp_s] (coordinates within\n+/- 1e3 m, the "
       "other numbers as above), with torque about each signed body axis; [] for the\ncouples", "", nullptr},
      P<&GyroParams::bias_rad_s>("gyro.bias_deg_h", "bias_rad_s", kDegH, Any(),
                                 "constant bias per body axis"),
      P<&GyroParams::arw_rad_sqrt_s>("gyro.arw_deg_sqrt_h", "arw_rad_sqrt_s", kDegSqrtH,
                                     NonNegative(), "angle random walk (white rate noise)"),
      P<&GyroParams::quantum_rad_s>("gyro.quantisation_deg_s", "quantum_rad_s", kDegS,
                                    NonNegative(), "output resolution (0: none)"),
      P<&GyroParams::sample_period_s>("gyro.sample_period_s", "sample_period_s", kSec,
                                      Positive(kMaxTimeS), "sample period"),
  };
}

std::vector<Parameter> ControlRows() {
  using C = ControllerParams;
  return {
      P<&S::control_enabled>("control.enabled", "control_enabled", kNone, Any(),
                             "false: a torque-free body"),
      P<&C::period_s>("control.period_s", "period_s", kSec, Positive(kMaxTimeS), "control cycle"),
      P<&C::bandwidth_rad_s>("control.bandwidth_rad_s", "bandwidth_rad_s", kRadS, Positive(),
                             "natural frequency of each axis' attitude loop"),
      P<&C::damping>("control.damping", "damping", kNone, Positive(),
                     "damping ratio of each axis' attitude loop"),
      P<&C::rate_limit_rad_s>("control.rate_limit_deg_s", "rate_limit_rad_s", kDegS, Positive(),
                              "turn-rate limit"),
      P<&C::rate_deadband_rad_s>("control.rate_deadband_deg_s", "rate_deadband_rad_s", kDegS,
                                 Positive(),
                                 "relay dead band on the rate error: a couple fires above it"),
      P<&C::hysteresis>("control.hysteresis", "hysteresis", kNone, {0.0, 1.0, false, true},
                        "relay hysteresis h: the relay stops below rate_deadband_deg_s * (1 - h)"),
      P<&C::rate_damping_enter_rad_s>("control.rate_damping_enter_deg_s",
                                      "rate_damping_enter_rad_s", kDegS, Positive(),
                                      "rate damping starts when a rate component exceeds this"),
      P<&C::rate_damping_exit_rad_s>("control.rate_damping_exit_deg_s", "rate_damping_exit_rad_s",
                                     kDegS, Positive(),
                                     "... and ends when every component is below this",
                                     "at most rate_damping_enter_deg_s"),
      P<&C::search_rate_rad_s>("control.search_rate_deg_s", "search_rate_rad_s", kDegS,
                               Positive(), "search rate when no face is lit"),
      Dir<&C::search_axis_B>("control.search_axis_b", "search_axis_B",
                             "the search turns about this body axis, perpendicular to the "
                             "boresight"),
      P<&C::search_max_turns>("control.search_max_turns", "search_max_turns", kNone,
                              Positive(1000.0),
                              "revolutions of search angle (search rate * time) before the "
                              "search gives up and waits:\nthe rates damped and held, no fuel "
                              "spent but on rate damping (a Sun hidden by an eclipse)"),
      P<&C::search_retry_s>("control.search_retry_s", "search_retry_s", kSec, Positive(kMaxTimeS),
                            "time in wait before the bounded search is tried again; default "
                            "longer than the longest\nlunar eclipse at 100 km (~48 min)"),
      P<&C::sun_confirm_s>("control.sun_confirm_s", "sun_confirm_s", kSec, NonNegative(kMaxTimeS),
                           "a reading that lasts this long without a break finds the Sun: it "
                           "ends a wait and\nstarts the bounded search afresh; shorter ones "
                           "(a biased cell's noise in the dark) do not"),
      P<&C::hold_enter_rad>("control.hold_enter_deg", "hold_enter_rad", kDegU, Positive(180.0),
                            "hold starts when the estimated angle to the target is below this"),
      P<&C::hold_exit_rad>("control.hold_exit_deg", "hold_exit_rad", kDegU, Positive(180.0),
                           "... and ends above this", "at least hold_enter_deg"),
      Dir<&C::e_target_B>("control.e_target_b", "e_target_B",
                          "the commanded Sun direction in the body frame (eq. 8): solar panels "
                          "(-Z) at the Sun"),
      P<&S::guard_estimate>("control.guard_estimate", "guard_estimate", kNone, Any(),
                            "steer by the estimate only when the sensor model fed with it gives "
                            "back the readings\n(each current within consistency_tolerance * "
                            "I_max); otherwise by the lit faces' normals"),
      P<&S::consistency_tolerance>("control.consistency_tolerance", "consistency_tolerance",
                                   kImax, Positive(),
                                   "largest misfit of a reading that fits (the guard, and the "
                                   "estimators that fit the model)"),
  };
}

std::vector<Parameter> SimRows() {
  return {
      P<&S::step_s>("sim.step_s", "step_s", kSec, Positive(), "integration step (RK4)",
                    "a whole number of nanoseconds dividing control.period_s"),
      P<&S::time_limit_s>("sim.time_limit_s", "time_limit_s", kSec, Positive(kMaxTimeS),
                          "the run ends here if it has not succeeded"),
      P<&S::stop_at_success>("sim.stop_at_success", "stop_at_success", kNone, Any(),
                             "end the run when the success window completes"),
      P<&S::phi_err_min_alpha_rad>("sim.phi_err_min_alpha_deg", "phi_err_min_alpha_rad", kDegU,
                                   Between(0.0, 180.0),
                                   "azimuth errors count only where the true off-boresight "
                                   "angle is at least this"),
      P<&S::seed>("sim.seed", "seed", kNone, Integers(0, kMaxSeed),
                  "the run's random seed (gyro noise)"),
  };
}

std::vector<Parameter> DispersionRows() {
  using D = DispersionParams;
  return {
      P<&D::enabled>("dispersion.enabled", "enabled", kNone, Any(),
                     "false: only the attitude and the rate are drawn"),
      P<&D::rate_max_rad_s>("dispersion.rate_max_deg_s", "rate_max_rad_s", kDegS,
                            NonNegative(360.0), "initial rate bound per axis"),
      P<&D::sensor_scale_sigma>("dispersion.sensor_scale_sigma", "sensor_scale_sigma", kNone,
                                NonNegative(0.3, true), "per-face scale-factor error of the sun "
                                "sensor"),
      P<&D::sensor_bias_sigma>("dispersion.sensor_bias_sigma", "sensor_bias_sigma", kImax,
                               NonNegative(1.0), "per-face bias"),
      P<&D::sensor_noise_max>("dispersion.sensor_noise_max", "sensor_noise_max", kImax,
                              NonNegative(1.0), "white-noise sigma per reading, uniform in "
                              "[0, max]"),
      P<&D::adc_bits_min>("dispersion.adc_bits_min", "adc_bits_min", kNone, Integers(0, 24),
                          "ADC bits, uniform integer in [min, max]; 0 and 0: no ADC"),
      P<&D::adc_bits_max>("dispersion.adc_bits_max", "adc_bits_max", kNone, Integers(0, 24),
                          "... and the most", "at least adc_bits_min"),
      P<&D::dark_threshold>("dispersion.dark_threshold", "dark_threshold", kImax,
                            NonNegative(1.0, true), "readings below this read 0 (not dispersed)"),
      P<&D::sensor_misalignment_sigma_rad>(
          "dispersion.sensor_misalignment_sigma_deg", "sensor_misalignment_sigma_rad", kDegU,
          NonNegative(180.0), "sensor mounting misalignment, per axis"),
      P<&D::gyro_bias_sigma_rad_s>("dispersion.gyro_bias_sigma_deg_h", "gyro_bias_sigma_rad_s",
                                   kDegH, NonNegative(), "gyro bias per axis"),
      P<&D::gyro_arw_max_rad_sqrt_s>("dispersion.gyro_arw_max_deg_sqrt_h",
                                     "gyro_arw_max_rad_sqrt_s", kDegSqrtH, NonNegative(),
                                     "gyro angle random walk, uniform in [0, max]"),
      P<&D::inertia_sigma>("dispersion.inertia_sigma", "inertia_sigma", kNone,
                           NonNegative(0.3, true),
                           "relative error of each principal moment of inertia (the controller "
                           "keeps the nominal)"),
      P<&D::thrust_sigma>("dispersion.thrust_sigma", "thrust_sigma", kNone, NonNegative(),
                          "relative thrust error of each thruster"),
      P<&D::thruster_misalignment_sigma_rad>(
          "dispersion.thruster_misalignment_sigma_deg", "thruster_misalignment_sigma_rad", kDegU,
          NonNegative(30.0),
          "misalignment of each thruster's direction (above about 5 some cases\nhave no thruster "
          "whose torque is within 25 deg of an axis: they fail with that reason)"),
      P<&D::orbit_phase>("dispersion.orbit_phase", "orbit_phase", kNone, Any(),
                         "with an orbit: the true anomaly at the epoch uniform in [0, 360) deg "
                         "(a\ncircular orbit's phase); no orbit: ignored"),
      P<&D::epoch_window_s>("dispersion.epoch_window_days", "epoch_window_s", kDays,
                            NonNegative(3653.0),
                            "with an orbit: the run starts uniform in [0, this] after "
                            "orbit.epoch_utc; no\norbit: ignored"),
      P<&D::fault_probability>("dispersion.fault_probability", "fault_probability", kNone,
                               Between(0.0, 1.0),
                               "the chance that a case has one injected fault (docs/faults.md); "
                               "0: no case has one"),
      P<&D::fault_kinds>("dispersion.fault_kinds", "fault_kinds", kNone, Any(),
                         "the fault classes a faulty case draws from, uniformly, each "
                         "\"component:kind\" as in\nthe key faults; a cell, thruster or gyro "
                         "axis (or all three) uniform, the value as\ndocs/faults.md says",
                         "each once, at least one"),
      P<&D::fault_start_min_s>("dispersion.fault_start_min_s", "fault_start_min_s", kSec,
                               NonNegative(kMaxTimeS),
                               "the drawn fault starts uniform in [min, max], to 0.1 s"),
      P<&D::fault_start_max_s>("dispersion.fault_start_max_s", "fault_start_max_s", kSec,
                               NonNegative(kMaxTimeS), "the end of that window",
                               "at least fault_start_min_s"),
      P<&CampaignParams::cases>("campaign.cases", "cases", kNone, Integers(1, kMaxCases),
                                "number of cases"),
      P<&CampaignParams::seed>("campaign.seed", "seed", kNone, Integers(0, kMaxSeed),
                               "the campaign seed: case k draws from (seed, k) alone"),
      P<&SuccessCriteria::angle_rad>("success.angle_deg", "angle_rad", kDegU, Positive(180.0),
                                     "the true Sun within this of e_target ..."),
      P<&SuccessCriteria::rate_rad_s>("success.rate_deg_s", "rate_rad_s", kDegS, Positive(),
                                      "... every rate component within this ..."),
      P<&SuccessCriteria::window_s>("success.window_s", "window_s", kSec, NonNegative(kMaxTimeS),
                                    "... for this long without a break"),
  };
}

std::vector<Parameter> OrbitRows() {
  using O = environment::OrbitParams;
  constexpr Unit kKm{"km", "km", 1.0};
  return {
      P<&O::central_body>("orbit.central_body", "central_body", kNone, Any(),
                          "\"none\" (the Sun fixed at spacecraft.sun_n, 1 AU away, never "
                          "hidden: the paper's case),\n\"moon\" or \"earth\": the orbit below "
                          "about that body, the Sun and the Moon from the ephemeris"),
      P<&O::epoch_utc>("orbit.epoch_utc", "epoch_utc", kNone, Any(),
                       "the instant of the elements, ISO 8601 UTC (\"2023-08-21T12:00:00Z\"), "
                       "years 1900..2100"),
      P<&O::epoch_offset_s>("orbit.epoch_offset_s", "epoch_offset_s", kSec,
                            Between(-kMaxOrbitOffsetS, kMaxOrbitOffsetS),
                            "the run starts this long after epoch_utc (the elements stay at "
                            "epoch_utc)"),
      P<&O::semi_major_axis_km>("orbit.semi_major_axis_km", "semi_major_axis_km", kKm,
                                Positive(), "semi-major axis a",
                                "periapsis a (1 - e) above the central body's surface"),
      P<&O::eccentricity>("orbit.eccentricity", "eccentricity", kNone, {0.0, 1.0, false, true},
                          "eccentricity e (elliptic)"),
      P<&O::inclination_rad>("orbit.inclination_deg", "inclination_rad", kDegU,
                             Between(0.0, 180.0), "inclination to the ICRF equator"),
      P<&O::raan_rad>("orbit.raan_deg", "raan_rad", kDegU, Any(),
                      "right ascension of the ascending node"),
      P<&O::arg_periapsis_rad>("orbit.arg_periapsis_deg", "arg_periapsis_rad", kDegU, Any(),
                               "argument of periapsis"),
      P<&O::true_anomaly_rad>("orbit.true_anomaly_deg", "true_anomaly_rad", kDegU, Any(),
                              "true anomaly at epoch_utc"),
      P<&O::onboard_sun_distance>("orbit.onboard_sun_distance", "onboard_sun_distance", kNone,
                                  Any(),
                                  "the flight software knows the Sun's distance (an onboard "
                                  "ephemeris) and rescales\nthe currents to 1 AU; false: it "
                                  "reads them as if at 1 AU. It never knows the shadow"),
  };
}

std::vector<Parameter> AlbedoRows() {
  using A = environment::AlbedoParams;
  return {
      P<&A::enabled>("albedo.enabled", "enabled", kNone, Any(),
                     "add the Moon's and the Earth's reflected sunlight to the cells' currents "
                     "(with an orbit;\nwithout one there is no body)"),
      P<&A::moon>("albedo.moon", "moon", kNone, Between(0.0, 1.0),
                  "the Moon's reflectance rho (a uniform Lambertian sphere)"),
      P<&A::earth>("albedo.earth", "earth", kNone, Between(0.0, 1.0),
                   "the Earth's reflectance rho (a uniform Lambertian sphere)"),
      P<&A::fsw_dark_threshold>("albedo.fsw_dark_threshold", "fsw_dark_threshold", kImax,
                                Between(0.0, 1.0),
                                "the flight software reads a current below this as dark before "
                                "it estimates: above\nthe orbit's largest reflected current, the "
                                "lit body is not taken for the Sun. 0: off"),
      P<&A::update_rad>("albedo.update_deg", "update_rad", kDegU, Between(0.0, 1.0),
                        "compute the reflected light anew once the geometry has moved by "
                        "more than this\n(docs/albedo.md: a common turn of the body and the "
                        "Sun, the spacecraft's, may go\nfurther); between, reuse the last "
                        "currents. 0: every control cycle"),
  };
}

std::vector<Parameter> FdirRows() {
  using F = fault::FdirParams;
  constexpr Unit kNm{"N m", "N m", 1.0};
  return {
      P<&F::enabled>("fdir.enabled", "enabled", kNone, Any(),
                     "the flight software's fault detection, isolation and recovery "
                     "(docs/faults.md): false, none"),
      P<&F::cell_confirm>("fdir.cell_confirm", "cell_confirm", kNone, Integers(1, 1000000),
                          "cells: readings in a row that name suspects (a cell off the track, or "
                          "an inconsistent\nreading) before a cell is suspected"),
      P<&F::cell_track_age_s>("fdir.cell_track_age_s", "cell_track_age_s", kSec,
                              Positive(kMaxTimeS),
                              "cells: the last good fix, carried by the gyro, predicts the "
                              "currents for this long"),
      P<&F::fix_scale_free_rad>("fdir.fix_scale_free_deg", "fix_scale_free_rad", kDegU,
                                Positive(180.0),
                                "fixes: an estimate farther than this from the direction its lit "
                                "faces give alone (the\nsame with any common dimming) is no good "
                                "fix for the cell track or the gyro check"),
      P<&F::cell_miss>("fdir.cell_miss", "cell_miss", kImax, Between(0.0, 1.0),
                       "cells: one cell this far from its predicted current, the other three "
                       "within half of it, is a suspect"),
      P<&F::cell_track_rad>("fdir.cell_track_deg", "cell_track_rad", kDegU, Positive(180.0),
                            "cells: of several suspects, the one whose three-cell estimate lies "
                            "within this of where the\ngyro carried the last good fix is "
                            "excluded"),
      P<&F::thruster_window_s>("fdir.thruster_window_s", "thruster_window_s", kSec,
                               Positive(kMaxTimeS),
                               "thrusters: the window of the momentum balance (gyro against "
                               "commands)"),
      P<&F::thruster_threshold_n_m>("fdir.thruster_threshold_n_m", "thruster_threshold_n_m", kNm,
                                    Positive(), "thrusters: an unexplained torque, window "
                                    "average, beyond this ..."),
      P<&F::thruster_relative>("fdir.thruster_relative", "thruster_relative", kNone,
                               NonNegative(), "... plus this fraction of the commanded torque's "
                               "average, is a thruster fault"),
      P<&F::thruster_confirm_s>("fdir.thruster_confirm_s", "thruster_confirm_s", kSec,
                                NonNegative(kMaxTimeS),
                                "thrusters: ... when it lasts a full window and this long"),
      P<&F::valves_closable>("fdir.valves_closable", "valves_closable", kNone, Any(),
                             "thrusters: the design can close one thruster's valve (a stuck-on "
                             "thruster is found\nby closing each candidate in turn, and stays "
                             "closed); false: it fires on"),
      P<&F::valve_test_s>("fdir.valve_test_s", "valve_test_s", kSec, Positive(kMaxTimeS),
                          "thrusters: how long a candidate's valve stays closed for the test",
                          "at least thruster_window_s + gyro.sample_period_s"),
      P<&F::gyro_window_s>("fdir.gyro_window_s", "gyro_window_s", kSec, Positive(kMaxTimeS),
                           "gyro: the Sun fixes this far apart are compared with the gyro's "
                           "turn between them"),
      P<&F::gyro_fix_min_current>("fdir.gyro_fix_min_current", "gyro_fix_min_current", kImax,
                                  Between(0.0, 1.0),
                                  "gyro: only fixes whose four currents all read above this are "
                                  "compared (a dark face\nreads its noise)"),
      P<&F::gyro_threshold_rad_s>("fdir.gyro_threshold_deg_s", "gyro_threshold_rad_s", kDegS,
                                  Positive(360.0),
                                  "gyro: a disagreement across the Sun line beyond this is a "
                                  "gyro fault ..."),
      P<&F::gyro_confirm_s>("fdir.gyro_confirm_s", "gyro_confirm_s", kSec, Positive(kMaxTimeS),
                            "gyro: ... when it lasts this long; then rates from the Sun fixes "
                            "replace the gyro's"),
      P<&F::sun_rate_window_s>("fdir.sun_rate_window_s", "sun_rate_window_s", kSec,
                               Positive(kMaxTimeS),
                               "gyro replaced: the fixes this far apart give the rate (across "
                               "the Sun line only)"),
  };
}

// The top-level keys, which a file writes before its first table.
std::vector<Parameter> TopRows() {
  return {
      {"faults", "faults", Group::kScenario, Kind::kFaults, kNone, Any(),
       "Injected faults (docs/faults.md), each an inline table {component, index, kind, "
       "start_s, duration_s, value}: component \"cell\" (index 1-4), \"thruster\" (1-N, the "
       "order of the list) or \"gyro\" (axis 1-3, 0 for all); kind for a cell \"dead\", "
       "\"stuck\" (reads value x I_max), \"stuck_max\", \"scale\" (gain value), \"noisy\" "
       "(extra sigma value x I_max); for a thruster \"stuck_off\", \"stuck_on\", \"scale\" "
       "(gain value); for the gyro \"stuck\", \"bias_step\" (value deg/s), \"noisy\" (sigma "
       "value deg/s); start_s [s] when it breaks, duration_s [s] how long (unset: to the end); "
       "[] for none",
       "", nullptr},
  };
}

std::vector<Parameter> AllRows() {
  std::vector<Parameter> rows;
  for (auto&& part :
       {TopRows(), SensorAndInitialRows(), BodyRows(), ControlRows(), SimRows(), DispersionRows(),
        OrbitRows(), AlbedoRows(), FdirRows()}) {
    rows.insert(rows.end(), part.begin(), part.end());
  }
  return rows;
}

// ---- Describing a range ------------------------------------------------------------------

// A bound as messages write it: whole numbers in full (1e7 as 10000000), others shortest.
std::string Bound(double v) {
  if (std::abs(v) < 1e16 && v == std::floor(v)) return fmt::format("{:.0f}", v);
  return fmt::format("{}", v);
}

// "0 < name < 90", "name >= 0", "" (any finite value), in the bounds given.
std::string Interval(std::string_view name, double min, double max, bool min_open,
                     bool max_open) {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max) {
    return fmt::format("{} {} {} {} {}", Bound(min), min_open ? "<" : "<=", name,
                       max_open ? "<" : "<=", Bound(max));
  }
  if (has_min) return fmt::format("{} {} {}", name, min_open ? ">" : ">=", Bound(min));
  if (has_max) return fmt::format("{} {} {}", name, max_open ? "<" : "<=", Bound(max));
  return "";
}

std::string_view Leaf(std::string_view key) { return key.substr(key.rfind('.') + 1); }

bool IsInteger(Kind kind) {
  return kind == Kind::kInt || kind == Kind::kLong || kind == Kind::kUint64;
}

// What the range allows, with bounds scaled by `scale`, naming `name` in `unit`.
std::string Allowed(const Parameter& p, std::string_view name, std::string_view unit,
                    double scale) {
  const Range& r = p.range;
  const std::string in = unit == "-" ? "" : fmt::format(" in {}", unit);
  const auto with = [](std::string head, const std::string& interval) {
    return interval.empty() ? head : head + ", " + interval;
  };
  switch (p.kind) {
    case Kind::kNumber:
      return with("a finite number" + in,
                  Interval(name, r.min * scale, r.max * scale, r.min_open, r.max_open));
    case Kind::kInt:
    case Kind::kLong:
    case Kind::kUint64:
      return fmt::format("an integer {}..{}", r.int_min, r.int_max);
    case Kind::kVector3:
      return with("three finite numbers" + in,
                  Interval("each", r.min * scale, r.max * scale, r.min_open, r.max_open));
    case Kind::kDirection:
      return "three finite numbers, not all zero";
    case Kind::kMatrix3:
      return "nine finite numbers" + in + ", row by row";
    case Kind::kBool:
      return "true or false";
    default:
      return "see `heliotrope config`";
  }
}

bool InSiRange(const Parameter& p, double v) {
  const Range& r = p.range;
  const double lo = r.min * p.unit.to_si, hi = r.max * p.unit.to_si;
  return std::isfinite(v) && (r.min_open ? v > lo : v >= lo) && (r.max_open ? v < hi : v <= hi);
}

std::string Show3(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z());
}

// Throws unless the member of `p` in `object` is in its range, in SI.
void CheckMember(const Parameter& p, const void* object, std::string_view prefix) {
  void* member = p.member(const_cast<void*>(object));  // read only
  const std::string field = std::string(prefix) + std::string(p.field);
  const auto fail = [&](const std::string& value) {
    throw ParameterError(field, value, AllowedInSi(p));
  };
  const auto check_integer = [&](std::int64_t v) {
    if (v < p.range.int_min || v > p.range.int_max) fail(fmt::format("{}", v));
  };
  switch (p.kind) {
    case Kind::kNumber: {
      const double v = *static_cast<const double*>(member);
      if (!InSiRange(p, v)) fail(fmt::format("{}", v));
      break;
    }
    case Kind::kInt:
      check_integer(*static_cast<const int*>(member));
      break;
    case Kind::kLong:
      check_integer(*static_cast<const long*>(member));
      break;
    case Kind::kUint64:  // a seed: the library takes any 64-bit one (a file stops at kMaxSeed)
      break;
    case Kind::kVector3: {
      const auto& v = *static_cast<const Eigen::Vector3d*>(member);
      for (double c : v) {
        if (!InSiRange(p, c)) fail(Show3(v));
      }
      break;
    }
    case Kind::kDirection: {
      const auto& v = *static_cast<const Eigen::Vector3d*>(member);
      if (!TryNormalize(v)) fail(Show3(v));
      break;
    }
    case Kind::kMatrix3: {
      const auto& m = *static_cast<const Eigen::Matrix3d*>(member);
      if (!m.allFinite()) fail(fmt::format("[{}]", fmt::join(m.reshaped<Eigen::RowMajor>(), ", ")));
      break;
    }
    default:
      break;
  }
}

// ---- The default document ----------------------------------------------------------------

constexpr std::string_view kPreamble =
    R"(# heliotrope configuration. Print it with `heliotrope config`, edit a copy, pass it with
# --config FILE, and override single keys with --set key=value. Every key below is declared
# once, in heliotrope/sim/parameters.cc, with its unit, range and default.
# A file is a regular file of at most 4 MiB; keys have at most 16 dotted parts, arrays and
# inline tables nest at most 16 deep; integers are 64-bit, numbers doubles.
)";

struct TableDoc {
  std::string_view name;
  std::string_view doc;
};

constexpr TableDoc kTables[] = {
    {"sensor", "The four-cell pyramid sun sensor (docs/specification.md section 2; the paper's "
               "eqs. 1-6)."},
    {"estimator", ""},
    {"initial", "The state at the start of `heliotrope simulate` (the default test turn, "
                "docs/specification.md section 5)."},
    {"spacecraft", ""},
    {"thrusters", "The default layout: 12 thrusters in six pure couples, +/- torque about each "
                  "body axis."},
    {"gyro", "The angular-rate sensor; the default is ideal."},
    {"control", "The CSO controller (docs/specification.md section 5; docs/control.md)."},
    {"sim", ""},
    {"dispersion",
     "The campaign's random cases (docs/specification.md section 6). Every case draws an "
     "attitude\nuniform over all rotations and a rate uniform in +/- rate_max_deg_s per axis; "
     "with enabled = true\nalso the parameters below (1 sigma, normal, unless \"max\": uniform "
     "in [0, max])."},
    {"campaign", ""},
    {"orbit", "Where the spacecraft flies (docs/environment.md): a two-body Kepler orbit about the "
              "Moon or the\nEarth, classical elements in the central body's frame with ICRF "
              "axes; the Sun and the Moon from\nthe ephemeris, the eclipse by either. "
              "\"none\" (the default): the fixed Sun, as without an orbit."},
    {"albedo", "Sunlight reflected by the Moon or the Earth onto the cells (docs/albedo.md): a "
               "sphere of uniform\nLambertian reflectance, lit to its terminator, added to the "
               "direct currents before the\nsensor errors wherever an orbit is set."},
    {"success", "docs/specification.md section 5: the run succeeds when the true Sun stays "
                "within angle_deg of\ne_target and every rate component within rate_deg_s, "
                "for window_s without a break."},
    {"fdir", "The flight software's fault detection, isolation and recovery (docs/faults.md, "
             "\"Detection and\nisolation on board\"): the cells from the model's consistency, "
             "the thrusters from the momentum\nbalance, the gyro from the Sun's motion. The "
             "defaults raise no detection in the default campaign."},
};

// "# " before each line of `text`, long lines wrapped at a space.
std::string Comment(std::string_view text) {
  constexpr std::size_t kWidth = 96;
  std::string out;
  while (!text.empty()) {
    std::size_t end = std::min(text.find('\n'), text.size());
    std::size_t next = std::min(end + 1, text.size());
    if (end > kWidth) {
      const std::size_t space = text.substr(0, kWidth).rfind(' ');
      if (space != std::string_view::npos && space > 0) {
        end = space;
        next = space + 1;
      }
    }
    out += fmt::format("# {}\n", text.substr(0, end));
    text.remove_prefix(next);
  }
  return out;
}

// A number in file units that reads back as exactly `si`, when one exists: the one of fewest
// significant digits, written shortest (70.0, not 69.99999999999999); a TOML float.
std::string FileNumber(double si, double to_si) {
  const double file = si / to_si;
  std::string text = fmt::format("{}", file);
  for (int digits = 1; digits <= 17; ++digits) {
    const double rounded = std::strtod(fmt::format("{:.{}g}", file, digits).c_str(), nullptr);
    if (rounded * to_si == si) {
      text = fmt::format("{}", rounded);
      break;
    }
  }
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

// The default of `p` as a TOML value.
std::string DefaultValue(const Parameter& p, Settings& defaults) {
  if (p.member == nullptr) return "[]";
  const void* m = p.member(GroupObject(defaults, p.group));
  const auto numbers = [&](const double* v, int n) {
    std::vector<std::string> items;
    for (int k = 0; k < n; ++k) items.push_back(FileNumber(v[k], p.unit.to_si));
    return fmt::format("[{}]", fmt::join(items, ", "));
  };
  switch (p.kind) {
    case Kind::kNumber:
      return FileNumber(*static_cast<const double*>(m), p.unit.to_si);
    case Kind::kInt:
      return fmt::format("{}", *static_cast<const int*>(m));
    case Kind::kLong:
      return fmt::format("{}", *static_cast<const long*>(m));
    case Kind::kUint64:
      return fmt::format("{}", *static_cast<const std::uint64_t*>(m));
    case Kind::kBool:
      return *static_cast<const bool*>(m) ? "true" : "false";
    case Kind::kString:
      return fmt::format("\"{}\"", *static_cast<const std::string*>(m));
    case Kind::kStrings:
      return fmt::format("[\"{}\"]",
                         fmt::join(*static_cast<const std::vector<std::string>*>(m), "\", \""));
    case Kind::kVector3:
    case Kind::kDirection:
      return numbers(static_cast<const Eigen::Vector3d*>(m)->data(), 3);
    case Kind::kMatrix3: {
      const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> rows =
          *static_cast<const Eigen::Matrix3d*>(m);
      return numbers(rows.data(), 9);
    }
    default:
      return "[]";
  }
}

// The comment above a key: "[unit] doc; range; rule".
std::string KeyComment(const Parameter& p) {
  std::string text(p.doc);
  const bool number = p.kind == Kind::kNumber || p.kind == Kind::kVector3;
  if (number || p.kind == Kind::kDirection || p.kind == Kind::kMatrix3) {
    text = fmt::format("[{}] {}", p.unit.file, text);
  }
  std::string range;
  if (number) {
    range = Interval(p.kind == Kind::kVector3 ? "each" : Leaf(p.key), p.range.min, p.range.max,
                     p.range.min_open, p.range.max_open);
    if (range.empty()) range = "finite";
  } else if (IsInteger(p.kind)) {
    range = fmt::format("an integer {}..{}", p.range.int_min, p.range.int_max);
  } else if (p.kind == Kind::kDirection) {
    range = "finite, not zero";
  }
  if (!p.rule.empty()) range += (range.empty() ? "" : ", ") + std::string(p.rule);
  return Comment(range.empty() ? text : text + "; " + range);
}

}  // namespace

std::span<const Parameter> Parameters() {
  static const std::vector<Parameter> rows = AllRows();
  return rows;
}

const Parameter* FindKey(std::string_view key) {
  for (const Parameter& p : Parameters()) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

const Parameter* FindPath(std::string_view path) {
  for (const Parameter& p : Parameters()) {
    const std::string_view prefix = GroupPrefix(p.group);
    if (path.size() == prefix.size() + p.field.size() && path.substr(0, prefix.size()) == prefix &&
        path.substr(prefix.size()) == p.field) {
      return &p;
    }
  }
  return nullptr;
}

std::string_view GroupPrefix(Group group) {
  switch (group) {
    case Group::kSensor:
      return "sensor.";
    case Group::kMount:
      return "sensor_mount.";
    case Group::kScenario:
      return "";
    case Group::kInitial:
      return "initial_sun.";
    case Group::kCouples:
      return "thrusters.";
    case Group::kGyro:
      return "gyro.";
    case Group::kControl:
      return "control.";
    case Group::kSuccess:
      return "success.";
    case Group::kDispersion:
      return "dispersion.";
    case Group::kCampaign:
      return "campaign.";
    case Group::kOrbit:
      return "orbit.";
    case Group::kFdir:
      return "fdir.";
    case Group::kAlbedo:
      return "albedo.";
  }
  return "";
}

void* GroupObject(Settings& s, Group group) {
  switch (group) {
    case Group::kSensor:
      return &s.scenario.sensor;
    case Group::kMount:
      return &s.scenario.sensor_mount;
    case Group::kScenario:
      return &s.scenario;
    case Group::kInitial:
      return &s.initial_sun;
    case Group::kCouples:
      return &s.couples;
    case Group::kGyro:
      return &s.scenario.gyro;
    case Group::kControl:
      return &s.scenario.control;
    case Group::kSuccess:
      return &s.scenario.success;
    case Group::kDispersion:
      return &s.dispersion;
    case Group::kCampaign:
      return &s.campaign;
    case Group::kOrbit:
      return &s.scenario.orbit;
    case Group::kFdir:
      return &s.scenario.fdir;
    case Group::kAlbedo:
      return &s.scenario.albedo;
  }
  return nullptr;
}

std::string AllowedInFile(const Parameter& p) {
  return Allowed(p, Leaf(p.key), p.unit.file, 1.0);
}

std::string AllowedInSi(const Parameter& p) { return Allowed(p, p.field, p.unit.si, p.unit.to_si); }

bool InRange(const Parameter& p, double v) {
  const Range& r = p.range;
  return std::isfinite(v) && (r.min_open ? v > r.min : v >= r.min) &&
         (r.max_open ? v < r.max : v <= r.max);
}

void CheckRanges(Group group, const void* object, std::string_view prefix) {
  for (const Parameter& p : Parameters()) {
    if (p.group == group && p.member != nullptr) CheckMember(p, object, prefix);
  }
}

std::string DefaultDocument() {
  Settings defaults;
  std::string out(kPreamble);
  std::string_view table;
  for (const Parameter& p : Parameters()) {
    const std::string_view name = p.key.substr(0, p.key.rfind('.'));
    if (name != table && name != p.key) {  // (a top-level key comes before every table)
      table = name;
      out += fmt::format("\n[{}]\n", name);
      for (const TableDoc& t : kTables) {
        if (t.name == name) out += Comment(t.doc);
      }
    }
    out += KeyComment(p);
    out += fmt::format("{} = {}\n", Leaf(p.key), DefaultValue(p, defaults));
  }
  return out;
}

}  // namespace heliotrope::sim

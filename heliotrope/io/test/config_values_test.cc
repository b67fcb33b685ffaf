// Every key of the parameter table set to a value other than its default, through --set
// style settings: the value that lands in the struct is checked in SI against a value
// computed here (degrees to radians, deg/h to rad/s, ...), not through the table. A key
// added to the table without a row here fails. And the library's default scenario is the
// configuration's default, field by field.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "heliotrope/environment/environment.h"
#include "heliotrope/io/config.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/parameters.h"

namespace heliotrope::io {
namespace {

struct ValueRow {
  std::string key;
  std::string value;  ///< a TOML literal other than the default
  std::function<void(const Config&)> check;
};

constexpr double kDegPerHour = 3600.0;  // deg/h = (deg / 3600) / s
constexpr double kMinutesPerHour = 60.0;  // deg/sqrt(h) = (deg / 60) / sqrt(s)

void ExpectVector(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(actual[k], expected[k]) << k;
}

// Where the Sun is seen in S at the start of the run.
Eigen::Vector3d InitialSunS(const sim::Scenario& s) {
  return s.sensor_mount.R_BS.transpose() * (s.q_NB.conjugate() * s.sun_N.normalized());
}

std::vector<ValueRow> SensorToThrusterRows() {
  return {
      {"faults",
       "[{component = \"cell\", index = 2, kind = \"stuck\", value = 0.5, start_s = 150.0}, "
       "{component = \"gyro\", index = 0, kind = \"bias_step\", value = 0.5, start_s = 10, "
       "duration_s = 20}, {component = \"thruster\", index = 12, kind = \"stuck_on\", start_s = 0}]",
       [](const Config& c) {
         const auto& f = c.scenario.faults;
         ASSERT_EQ(f.size(), 3u);
         EXPECT_EQ(fault::Labels(f), "cell2:stuck@150;gyro0:bias_step@10+20;thruster12:stuck_on@0");
         EXPECT_EQ(f[0].value, 0.5);
         EXPECT_DOUBLE_EQ(f[1].value, DegToRad(0.5));  // deg/s in the file
         EXPECT_TRUE(std::isinf(f[2].duration_s));
       }},
      {"sensor.beta_deg", "60", [](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.sensor.beta, kPi / 3); }},
      {"sensor.alpha_m_deg", "71",
       [](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.sensor.alpha_m, 71.0 * kPi / 180.0); }},
      {"sensor.eps_pr_deg", "88",
       [](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.sensor.eps_pr, 88.0 * kPi / 180.0); }},
      {"sensor.i_max", "2.5", [](const Config& c) { EXPECT_EQ(c.scenario.sensor.i_max, 2.5); }},
      {"sensor.r_bs", "[0, 0, 1, 0, -1, 0, 1, 0, 0]",
       [](const Config& c) {
         Eigen::Matrix3d r;
         r << 0, 0, 1, 0, -1, 0, 1, 0, 0;
         EXPECT_EQ(c.scenario.sensor_mount.R_BS, r);
       }},
      {"estimator.name", "\"paper\"",
       [](const Config& c) { EXPECT_EQ(c.scenario.estimator_name, "paper"); }},
      {"estimator.coast_max_s", "120",
       [](const Config& c) { EXPECT_EQ(c.scenario.coast_max_s, 120.0); }},
      {"initial.sun_alpha_deg", "40",
       [](const Config& c) {
         EXPECT_NEAR(OffBoresightAngle(InitialSunS(c.scenario)), 40.0 * kPi / 180.0, 1e-12);
       }},
      {"initial.sun_phi_deg", "-90",
       [](const Config& c) {
         EXPECT_NEAR(Azimuth(InitialSunS(c.scenario)), 270.0 * kPi / 180.0, 1e-12);
       }},
      {"initial.rate_deg_s", "[1, -2, 0.5]",
       [](const Config& c) {
         ExpectVector(c.scenario.w_NB_B, Eigen::Vector3d(1, -2, 0.5) * (kPi / 180.0));
       }},
      {"initial.attitude", "[0, 1, 0, 0]",
       [](const Config& c) {
         EXPECT_NEAR(std::abs(c.scenario.q_NB.x()), 1.0, 1e-15);
         EXPECT_NEAR(c.scenario.q_NB.w(), 0.0, 1e-15);
       }},
      {"spacecraft.inertia_kg_m2", "[100, 0, 0, 0, 200, 0, 0, 0, 300]",
       [](const Config& c) {
         EXPECT_EQ(c.scenario.inertia_kg_m2, Eigen::Vector3d(100, 200, 300).asDiagonal().toDenseMatrix());
       }},
      {"spacecraft.sun_n", "[0, 2, 0]",
       [](const Config& c) { EXPECT_EQ(c.scenario.sun_N.normalized(), Eigen::Vector3d::UnitY()); }},
      {"spacecraft.disturbance_n_m", "[0.001, 0, -0.002]",
       [](const Config& c) { ExpectVector(c.scenario.disturbance_B, {0.001, 0, -0.002}); }},
      {"thrusters.thrust_n", "7",
       [](const Config& c) {
         for (const auto& t : c.scenario.thrusters) EXPECT_EQ(t.thrust_n, 7.0);
       }},
      {"thrusters.lever_arm_m", "0.5",
       [](const Config& c) {
         for (const auto& t : c.scenario.thrusters) EXPECT_DOUBLE_EQ(t.position_B.norm(), 0.5);
       }},
      {"thrusters.min_on_time_s", "0.05",
       [](const Config& c) {
         for (const auto& t : c.scenario.thrusters) EXPECT_EQ(t.min_on_time_s, 0.05);
       }},
      {"thrusters.isp_s", "300",
       [](const Config& c) {
         for (const auto& t : c.scenario.thrusters) EXPECT_EQ(t.isp_s, 300.0);
       }},
      {"thrusters.custom",
       "[[0, 1, 0, 0, 0, 1, 5, 0.02, 220], [0, -1, 0, 0, 0, -1, 5, 0.02, 220], "
       "[0, 0, 1, 0, 1, 0, 5, 0.02, 220], [0, 0, -1, 0, -1, 0, 5, 0.02, 220], "
       "[0, 0, 1, 0, -1, 0, 5, 0.02, 220], [0, 0, -1, 0, 1, 0, 5, 0.02, 220], "
       "[1, 0, 0, 0, 0, 1, 5, 0.02, 220], [-1, 0, 0, 0, 0, -1, 5, 0.02, 220], "
       "[0, 1, 0, 0, 0, -1, 5, 0.02, 220], [0, -1, 0, 0, 0, 1, 5, 0.02, 220], "
       "[1, 0, 0, 0, 0, -1, 4, 0.03, 230], [-1, 0, 0, 0, 0, 1, 4, 0.03, 230], "
       "[0, 1, 0, 1, 0, 0, 5, 0.02, 220], [0, -1, 0, -1, 0, 0, 5, 0.02, 220], "
       "[0, 1, 0, -1, 0, 0, 5, 0.02, 220], [0, -1, 0, 1, 0, 0, 5, 0.02, 220]]",
       [](const Config& c) {
         ASSERT_EQ(c.scenario.thrusters.size(), 16u);
         EXPECT_EQ(c.scenario.thrusters[10].thrust_n, 4.0);
         EXPECT_EQ(c.scenario.thrusters[10].isp_s, 230.0);
       }},
  };
}

std::vector<ValueRow> GyroToSimRows() {
  const auto& control = [](const Config& c) -> const control::ControllerParams& {
    return c.scenario.control;
  };
  const double deg = kPi / 180.0;
  return {
      {"gyro.bias_deg_h", "[1, 2, 3]",
       [=](const Config& c) {
         ExpectVector(c.scenario.gyro.bias_rad_s, Eigen::Vector3d(1, 2, 3) * deg / kDegPerHour);
       }},
      {"gyro.arw_deg_sqrt_h", "0.3",
       [=](const Config& c) {
         EXPECT_DOUBLE_EQ(c.scenario.gyro.arw_rad_sqrt_s, 0.3 * deg / kMinutesPerHour);
       }},
      {"gyro.quantisation_deg_s", "0.001",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.gyro.quantum_rad_s, 0.001 * deg); }},
      {"gyro.sample_period_s", "0.05",
       [](const Config& c) { EXPECT_EQ(c.scenario.gyro.sample_period_s, 0.05); }},
      {"control.enabled", "false", [](const Config& c) { EXPECT_FALSE(c.scenario.control_enabled); }},
      {"control.period_s", "0.2", [=](const Config& c) { EXPECT_EQ(control(c).period_s, 0.2); }},
      {"control.bandwidth_rad_s", "0.3",
       [=](const Config& c) { EXPECT_EQ(control(c).bandwidth_rad_s, 0.3); }},
      {"control.damping", "0.7", [=](const Config& c) { EXPECT_EQ(control(c).damping, 0.7); }},
      {"control.rate_limit_deg_s", "2",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(control(c).rate_limit_rad_s, 2 * deg); }},
      {"control.rate_deadband_deg_s", "0.02",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(control(c).rate_deadband_rad_s, 0.02 * deg); }},
      {"control.hysteresis", "0.5", [=](const Config& c) { EXPECT_EQ(control(c).hysteresis, 0.5); }},
      {"control.rate_damping_enter_deg_s", "2",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(control(c).rate_damping_enter_rad_s, 2 * deg); }},
      {"control.rate_damping_exit_deg_s", "0.5",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(control(c).rate_damping_exit_rad_s, 0.5 * deg); }},
      {"control.search_rate_deg_s", "0.25",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(control(c).search_rate_rad_s, 0.25 * deg); }},
      {"control.search_axis_b", "[0, 3, 0]",
       [=](const Config& c) { EXPECT_EQ(control(c).search_axis_B.normalized(), Eigen::Vector3d::UnitY()); }},
      {"control.search_max_turns", "2.5",
       [=](const Config& c) { EXPECT_EQ(control(c).search_max_turns, 2.5); }},
      {"control.search_retry_s", "600",
       [=](const Config& c) { EXPECT_EQ(control(c).search_retry_s, 600.0); }},
      {"control.sun_confirm_s", "0.5",
       [=](const Config& c) { EXPECT_EQ(control(c).sun_confirm_s, 0.5); }},
      {"control.hold_enter_deg", "2",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(control(c).hold_enter_rad, 2 * deg); }},
      {"control.hold_exit_deg", "5",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(control(c).hold_exit_rad, 5 * deg); }},
      {"control.e_target_b", "[0, 0, 2]",
       [=](const Config& c) { EXPECT_EQ(control(c).e_target_B.normalized(), Eigen::Vector3d::UnitZ()); }},
      {"control.guard_estimate", "false", [](const Config& c) { EXPECT_FALSE(c.scenario.guard_estimate); }},
      {"control.consistency_tolerance", "0.01",
       [](const Config& c) { EXPECT_EQ(c.scenario.consistency_tolerance, 0.01); }},
      {"sim.step_s", "0.05", [](const Config& c) { EXPECT_EQ(c.scenario.step_s, 0.05); }},
      {"sim.time_limit_s", "600", [](const Config& c) { EXPECT_EQ(c.scenario.time_limit_s, 600.0); }},
      {"sim.stop_at_success", "false", [](const Config& c) { EXPECT_FALSE(c.scenario.stop_at_success); }},
      {"sim.phi_err_min_alpha_deg", "10",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.phi_err_min_alpha_rad, 10 * deg); }},
      {"sim.seed", "42", [](const Config& c) { EXPECT_EQ(c.scenario.seed, 42u); }},
  };
}

std::vector<ValueRow> CampaignRows() {
  const double deg = kPi / 180.0;
  return {
      {"dispersion.enabled", "false", [](const Config& c) { EXPECT_FALSE(c.dispersion.enabled); }},
      {"dispersion.rate_max_deg_s", "2",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.dispersion.rate_max_rad_s, 2 * deg); }},
      {"dispersion.sensor_scale_sigma", "0.1",
       [](const Config& c) { EXPECT_EQ(c.dispersion.sensor_scale_sigma, 0.1); }},
      {"dispersion.sensor_bias_sigma", "0.01",
       [](const Config& c) { EXPECT_EQ(c.dispersion.sensor_bias_sigma, 0.01); }},
      {"dispersion.sensor_noise_max", "0",
       [](const Config& c) { EXPECT_EQ(c.dispersion.sensor_noise_max, 0.0); }},
      {"dispersion.adc_bits_min", "8", [](const Config& c) { EXPECT_EQ(c.dispersion.adc_bits_min, 8); }},
      {"dispersion.adc_bits_max", "12", [](const Config& c) { EXPECT_EQ(c.dispersion.adc_bits_max, 12); }},
      {"dispersion.dark_threshold", "0.05",
       [](const Config& c) { EXPECT_EQ(c.dispersion.dark_threshold, 0.05); }},
      {"dispersion.sensor_misalignment_sigma_deg", "1",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.dispersion.sensor_misalignment_sigma_rad, deg); }},
      {"dispersion.gyro_bias_sigma_deg_h", "2",
       [=](const Config& c) {
         EXPECT_DOUBLE_EQ(c.dispersion.gyro_bias_sigma_rad_s, 2 * deg / kDegPerHour);
       }},
      {"dispersion.gyro_arw_max_deg_sqrt_h", "0.1",
       [=](const Config& c) {
         EXPECT_DOUBLE_EQ(c.dispersion.gyro_arw_max_rad_sqrt_s, 0.1 * deg / kMinutesPerHour);
       }},
      {"dispersion.inertia_sigma", "0.1", [](const Config& c) { EXPECT_EQ(c.dispersion.inertia_sigma, 0.1); }},
      {"dispersion.thrust_sigma", "0.1", [](const Config& c) { EXPECT_EQ(c.dispersion.thrust_sigma, 0.1); }},
      {"dispersion.thruster_misalignment_sigma_deg", "20",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.dispersion.thruster_misalignment_sigma_rad, 20 * deg); }},
      {"dispersion.orbit_phase", "false",
       [](const Config& c) { EXPECT_FALSE(c.dispersion.orbit_phase); }},
      {"dispersion.epoch_window_days", "30",
       [](const Config& c) { EXPECT_EQ(c.dispersion.epoch_window_s, 30 * 86400.0); }},
      {"dispersion.fault_probability", "0.25",
       [](const Config& c) { EXPECT_EQ(c.dispersion.fault_probability, 0.25); }},
      {"dispersion.fault_kinds", "[\"gyro:stuck\", \"cell:dead\"]",
       [](const Config& c) {
         EXPECT_EQ(c.dispersion.fault_kinds, (std::vector<std::string>{"gyro:stuck", "cell:dead"}));
       }},
      {"dispersion.fault_start_min_s", "12.5",
       [](const Config& c) { EXPECT_EQ(c.dispersion.fault_start_min_s, 12.5); }},
      {"dispersion.fault_start_max_s", "40",
       [](const Config& c) { EXPECT_EQ(c.dispersion.fault_start_max_s, 40.0); }},
      {"campaign.cases", "3", [](const Config& c) { EXPECT_EQ(c.cases, 3); }},
      {"campaign.seed", "7", [](const Config& c) { EXPECT_EQ(c.campaign_seed, 7u); }},
      {"success.angle_deg", "5",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.success.angle_rad, 5 * deg); }},
      {"success.rate_deg_s", "0.1",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.success.rate_rad_s, 0.1 * deg); }},
      {"success.window_s", "0", [](const Config& c) { EXPECT_EQ(c.scenario.success.window_s, 0.0); }},
  };
}

std::vector<ValueRow> OrbitRows() {
  const double deg = DegToRad(1.0);
  return {
      {"orbit.central_body", "\"moon\"",
       [](const Config& c) { EXPECT_EQ(c.scenario.orbit.central_body, "moon"); }},
      {"orbit.epoch_utc", "\"2024-01-01T00:00:00Z\"",
       [](const Config& c) { EXPECT_EQ(c.scenario.orbit.epoch_utc, "2024-01-01T00:00:00Z"); }},
      {"orbit.epoch_offset_s", "86400",
       [](const Config& c) { EXPECT_EQ(c.scenario.orbit.epoch_offset_s, 86400.0); }},
      {"orbit.semi_major_axis_km", "1900",
       [](const Config& c) { EXPECT_EQ(c.scenario.orbit.semi_major_axis_km, 1900.0); }},
      {"orbit.eccentricity", "0.02",
       [](const Config& c) { EXPECT_EQ(c.scenario.orbit.eccentricity, 0.02); }},
      {"orbit.inclination_deg", "45",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.orbit.inclination_rad, 45 * deg); }},
      {"orbit.raan_deg", "30",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.orbit.raan_rad, 30 * deg); }},
      {"orbit.arg_periapsis_deg", "10",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.orbit.arg_periapsis_rad, 10 * deg); }},
      {"orbit.true_anomaly_deg", "-90",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.orbit.true_anomaly_rad, -90 * deg); }},
      {"orbit.onboard_sun_distance", "false",
       [](const Config& c) { EXPECT_FALSE(c.scenario.orbit.onboard_sun_distance); }},
      {"albedo.enabled", "false",
       [](const Config& c) { EXPECT_FALSE(c.scenario.albedo.enabled); }},
      {"albedo.moon", "0.2", [](const Config& c) { EXPECT_EQ(c.scenario.albedo.moon, 0.2); }},
      {"albedo.earth", "0.35", [](const Config& c) { EXPECT_EQ(c.scenario.albedo.earth, 0.35); }},
      {"albedo.update_deg", "0.5",
       [](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.albedo.update_rad, DegToRad(0.5)); }},
      {"albedo.fsw_dark_threshold", "0.08",
       [](const Config& c) { EXPECT_EQ(c.scenario.albedo.fsw_dark_threshold, 0.08); }},
      {"fdir.enabled", "false", [](const Config& c) { EXPECT_FALSE(c.scenario.fdir.enabled); }},
      {"fdir.cell_confirm", "3", [](const Config& c) { EXPECT_EQ(c.scenario.fdir.cell_confirm, 3); }},
      {"fdir.cell_track_age_s", "5",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.cell_track_age_s, 5.0); }},
      {"fdir.cell_miss", "0.2", [](const Config& c) { EXPECT_EQ(c.scenario.fdir.cell_miss, 0.2); }},
      {"fdir.cell_track_deg", "3",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.fdir.cell_track_rad, 3 * deg); }},
      {"fdir.thruster_window_s", "0.5",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.thruster_window_s, 0.5); }},
      {"fdir.thruster_threshold_n_m", "2",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.thruster_threshold_n_m, 2.0); }},
      {"fdir.thruster_relative", "0.3",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.thruster_relative, 0.3); }},
      {"fdir.thruster_confirm_s", "1",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.thruster_confirm_s, 1.0); }},
      {"fdir.valves_closable", "false",
       [](const Config& c) { EXPECT_FALSE(c.scenario.fdir.valves_closable); }},
      {"fdir.valve_test_s", "3", [](const Config& c) { EXPECT_EQ(c.scenario.fdir.valve_test_s, 3.0); }},
      {"fdir.gyro_window_s", "3",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.gyro_window_s, 3.0); }},
      {"fdir.fix_scale_free_deg", "3",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.fdir.fix_scale_free_rad, 3 * deg); }},
      {"fdir.gyro_fix_min_current", "0.1",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.gyro_fix_min_current, 0.1); }},
      {"fdir.gyro_threshold_deg_s", "0.3",
       [=](const Config& c) { EXPECT_DOUBLE_EQ(c.scenario.fdir.gyro_threshold_rad_s, 0.3 * deg); }},
      {"fdir.gyro_confirm_s", "1",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.gyro_confirm_s, 1.0); }},
      {"fdir.sun_rate_window_s", "1",
       [](const Config& c) { EXPECT_EQ(c.scenario.fdir.sun_rate_window_s, 1.0); }},
  };
}

std::vector<ValueRow> AllRows() {
  std::vector<ValueRow> rows;
  for (auto&& part : {SensorToThrusterRows(), GyroToSimRows(), CampaignRows(), OrbitRows()}) {
    rows.insert(rows.end(), part.begin(), part.end());
  }
  return rows;
}

TEST(ConfigValuesTest, EveryKeyLandsInItsMemberInSi) {
  const Config defaults = ParseConfig(std::nullopt, "", {});
  std::map<std::string, std::string> default_values;
  for (const ResolvedKey& key : defaults.resolved) default_values[key.key] = key.value;
  std::set<std::string> covered;
  for (const ValueRow& row : AllRows()) {
    SCOPED_TRACE(row.key + "=" + row.value);
    EXPECT_TRUE(covered.insert(row.key).second) << "two rows";
    ASSERT_NE(sim::FindKey(row.key), nullptr) << "not a key of the parameter table";
    const Config config = ParseConfig(std::nullopt, "", {row.key + "=" + row.value});
    for (const ResolvedKey& key : config.resolved) {
      if (key.key == row.key) {
        EXPECT_NE(key.value, default_values[row.key]) << "the default";
      }
    }
    row.check(config);
  }
  for (const sim::Parameter& p : sim::Parameters()) {
    EXPECT_TRUE(covered.count(std::string(p.key)))
        << "the key " << p.key << " has no row in config_values_test.cc";
  }
  EXPECT_EQ(covered.size(), defaults.resolved.size());
}

// With an orbit, "where the Sun is first seen" (initial.sun_alpha_deg, initial.sun_phi_deg)
// is where the orbit's Sun is at t = 0, not spacecraft.sun_n.
TEST(ConfigValuesTest, TheInitialSunAnglesAreTheOrbitsSunAtTheStart) {
  const Config c = ParseConfig(std::nullopt, "",
                               {"orbit.central_body=moon", "initial.sun_alpha_deg=40",
                                "initial.sun_phi_deg=110"});
  const auto world = environment::MakeEnvironment(c.scenario.orbit, c.scenario.time_limit_s);
  ASSERT_NE(world, nullptr);
  const Eigen::Vector3d sun_N = world->At(0.0).sun_N;
  EXPECT_GT((sun_N - c.scenario.sun_N.normalized()).norm(), 0.1);  // not the fixed one
  const Eigen::Vector3d sun_S =
      c.scenario.sensor_mount.R_BS.transpose() * (c.scenario.q_NB.conjugate() * sun_N);
  EXPECT_NEAR(OffBoresightAngle(sun_S), DegToRad(40.0), 1e-12);
  EXPECT_NEAR(Azimuth(sun_S), DegToRad(110.0), 1e-12);
}

void ExpectSameThrusters(const std::vector<dynamics::Thruster>& a,
                         const std::vector<dynamics::Thruster>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].position_B, b[k].position_B) << k;
    EXPECT_EQ(a[k].direction_B, b[k].direction_B) << k;
    EXPECT_EQ(a[k].thrust_n, b[k].thrust_n) << k;
    EXPECT_EQ(a[k].min_on_time_s, b[k].min_on_time_s) << k;
    EXPECT_EQ(a[k].isp_s, b[k].isp_s) << k;
  }
}

void ExpectSameControl(const control::ControllerParams& a, const control::ControllerParams& b) {
  EXPECT_EQ(a.period_s, b.period_s);
  EXPECT_EQ(a.bandwidth_rad_s, b.bandwidth_rad_s);
  EXPECT_EQ(a.damping, b.damping);
  EXPECT_EQ(a.rate_limit_rad_s, b.rate_limit_rad_s);
  EXPECT_EQ(a.rate_deadband_rad_s, b.rate_deadband_rad_s);
  EXPECT_EQ(a.hysteresis, b.hysteresis);
  EXPECT_EQ(a.rate_damping_enter_rad_s, b.rate_damping_enter_rad_s);
  EXPECT_EQ(a.rate_damping_exit_rad_s, b.rate_damping_exit_rad_s);
  EXPECT_EQ(a.search_rate_rad_s, b.search_rate_rad_s);
  EXPECT_EQ(a.search_axis_B, b.search_axis_B);
  EXPECT_EQ(a.hold_enter_rad, b.hold_enter_rad);
  EXPECT_EQ(a.hold_exit_rad, b.hold_exit_rad);
  EXPECT_EQ(a.e_target_B, b.e_target_B);
}

TEST(ConfigValuesTest, TheLibrarysDefaultScenarioIsTheConfigurationsDefault) {
  const sim::Scenario lib;
  const Config cli = ParseConfig(std::nullopt, "", {});
  const sim::Scenario& s = cli.scenario;
  EXPECT_EQ(s.sensor.beta, lib.sensor.beta);
  EXPECT_EQ(s.sensor.alpha_m, lib.sensor.alpha_m);
  EXPECT_EQ(s.sensor.eps_pr, lib.sensor.eps_pr);
  EXPECT_EQ(s.sensor.i_max, lib.sensor.i_max);
  EXPECT_EQ(s.sensor_errors.scale, lib.sensor_errors.scale);
  EXPECT_EQ(s.sensor_errors.bias, lib.sensor_errors.bias);
  EXPECT_EQ(s.sensor_errors.noise_sigma, lib.sensor_errors.noise_sigma);
  EXPECT_EQ(s.sensor_errors.adc_bits, lib.sensor_errors.adc_bits);
  EXPECT_EQ(s.sensor_errors.dark_threshold, lib.sensor_errors.dark_threshold);
  EXPECT_EQ(s.sensor_misalignment_rad, lib.sensor_misalignment_rad);
  EXPECT_EQ(s.sensor_mount.R_BS, lib.sensor_mount.R_BS);
  EXPECT_EQ(s.estimator_name, lib.estimator_name);
  EXPECT_EQ(s.estimator_name, "tracking");
  EXPECT_EQ(s.inertia_kg_m2, lib.inertia_kg_m2);
  ExpectSameThrusters(s.thrusters, lib.thrusters);
  EXPECT_FALSE(s.model_inertia_kg_m2.has_value());
  EXPECT_FALSE(s.model_thrusters.has_value());
  EXPECT_EQ(s.gyro.bias_rad_s, lib.gyro.bias_rad_s);
  EXPECT_EQ(s.gyro.arw_rad_sqrt_s, lib.gyro.arw_rad_sqrt_s);
  EXPECT_EQ(s.gyro.quantum_rad_s, lib.gyro.quantum_rad_s);
  EXPECT_EQ(s.gyro.sample_period_s, lib.gyro.sample_period_s);
  ExpectSameControl(s.control, lib.control);
  EXPECT_EQ(s.control_enabled, lib.control_enabled);
  EXPECT_EQ(s.guard_estimate, lib.guard_estimate);
  EXPECT_EQ(s.consistency_tolerance, lib.consistency_tolerance);
  EXPECT_EQ(s.sun_N, lib.sun_N);
  EXPECT_EQ(s.q_NB.coeffs(), lib.q_NB.coeffs());
  EXPECT_EQ(s.w_NB_B, lib.w_NB_B);
  EXPECT_EQ(s.disturbance_B, lib.disturbance_B);
  EXPECT_EQ(s.step_s, lib.step_s);
  EXPECT_EQ(s.time_limit_s, lib.time_limit_s);
  EXPECT_EQ(s.success.angle_rad, lib.success.angle_rad);
  EXPECT_EQ(s.success.rate_rad_s, lib.success.rate_rad_s);
  EXPECT_EQ(s.success.window_s, lib.success.window_s);
  EXPECT_EQ(s.stop_at_success, lib.stop_at_success);
  EXPECT_EQ(s.phi_err_min_alpha_rad, lib.phi_err_min_alpha_rad);
  EXPECT_EQ(s.seed, lib.seed);
  // The default is the test turn of `heliotrope simulate`: the Sun at 85 deg, 30 deg in S.
  EXPECT_NEAR(OffBoresightAngle(InitialSunS(lib)), 85.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(Azimuth(InitialSunS(lib)), 30.0 * kPi / 180.0, 1e-12);
}

TEST(ConfigValuesTest, TheLibrarysDefaultDispersionAndCampaignAreTheConfigurationsDefault) {
  const campaign::DispersionParams lib;
  const sim::CampaignParams lib_campaign;
  const Config cli = ParseConfig(std::nullopt, "", {});
  const campaign::DispersionParams& d = cli.dispersion;
  EXPECT_EQ(d.enabled, lib.enabled);
  EXPECT_EQ(d.rate_max_rad_s, lib.rate_max_rad_s);
  EXPECT_EQ(d.sensor_scale_sigma, lib.sensor_scale_sigma);
  EXPECT_EQ(d.sensor_bias_sigma, lib.sensor_bias_sigma);
  EXPECT_EQ(d.sensor_noise_max, lib.sensor_noise_max);
  EXPECT_EQ(d.adc_bits_min, lib.adc_bits_min);
  EXPECT_EQ(d.adc_bits_max, lib.adc_bits_max);
  EXPECT_EQ(d.dark_threshold, lib.dark_threshold);
  EXPECT_EQ(d.sensor_misalignment_sigma_rad, lib.sensor_misalignment_sigma_rad);
  EXPECT_EQ(d.gyro_bias_sigma_rad_s, lib.gyro_bias_sigma_rad_s);
  EXPECT_EQ(d.gyro_arw_max_rad_sqrt_s, lib.gyro_arw_max_rad_sqrt_s);
  EXPECT_EQ(d.inertia_sigma, lib.inertia_sigma);
  EXPECT_EQ(d.thrust_sigma, lib.thrust_sigma);
  EXPECT_EQ(d.thruster_misalignment_sigma_rad, lib.thruster_misalignment_sigma_rad);
  EXPECT_EQ(cli.cases, lib_campaign.cases);
  EXPECT_EQ(cli.campaign_seed, lib_campaign.seed);
}

TEST(ConfigValuesTest, TheDefaultDocumentReadBackIsTheDefaultExactly) {
  // `heliotrope config > f; heliotrope simulate --config f`: every number printed reads back
  // as the very double of the default.
  const Config from_file = ParseConfig(DefaultConfigToml(), "default.toml", {});
  const Config from_nothing = ParseConfig(std::nullopt, "", {});
  ASSERT_EQ(from_file.resolved.size(), from_nothing.resolved.size());
  for (std::size_t k = 0; k < from_file.resolved.size(); ++k) {
    EXPECT_EQ(from_file.resolved[k].value, from_nothing.resolved[k].value);
  }
  EXPECT_EQ(from_file.scenario.sensor.beta, sim::Scenario{}.sensor.beta);
  EXPECT_EQ(from_file.scenario.q_NB.coeffs(), sim::Scenario{}.q_NB.coeffs());
  EXPECT_EQ(from_file.dispersion.gyro_bias_sigma_rad_s,
            campaign::DispersionParams{}.gyro_bias_sigma_rad_s);
}

}  // namespace
}  // namespace heliotrope::io

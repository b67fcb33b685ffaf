#include "heliotrope/io/config.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/dynamics/rigid_body.h"
#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::io {
namespace {

// Keep every key documented with its unit: this text is what `heliotrope config` prints.
constexpr std::string_view kDefaultToml =
    R"(# heliotrope configuration. Print it with `heliotrope config`, edit a copy, pass it with
# --config FILE, and override single keys with --set key=value.

[sensor]
# The four-cell pyramid sun sensor (SPEC section 2; the paper's eqs. 1-6).
# [deg] tilt of each face to the base plane, 0 < beta_deg < 90.
# Default arctan(sqrt 6), which puts the paper's alpha_gr at 60 deg.
beta_deg = 67.79234570140352
# [deg] largest off-boresight angle at which no cell is shaded by the baffle, 0 < alpha_m_deg < 90
alpha_m_deg = 70.0
# [deg] incidence angle from which a cell gives no current (total reflection), 0 < eps_pr_deg <= 90
eps_pr_deg = 85.0
# [current unit, e.g. mA] current of a fully lit cell at normal incidence, > 0
i_max = 1.0

# [-] sensor-to-body rotation R_BS, row by row (eq. 7); a proper rotation. SF +X is BF -Z.
r_bs = [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0]

[estimator]
# Sun-direction recovery: "tracking" (gyro-aided, the best we measured: docs/estimators.md),
# "model" (inverts the full sensor model: shading, cut-off, dark faces; one reading at a
# time), "wls" (weighted least squares baseline) or "paper" (SPEC section 3, the paper's).
name = "tracking"

[initial]
# The state at the start of `heliotrope simulate` (the default test turn, SPEC section 5).
# [deg] where the Sun is first seen in the sensor frame: off-boresight angle, 0..180
sun_alpha_deg = 85.0
# [deg] ... and its azimuth from +Y towards +Z
sun_phi_deg = 30.0
# [deg/s] initial body rate, body frame (x, y, z)
rate_deg_s = [0.05, -0.03, 0.02]
# [-] initial attitude q_NB as (w, x, y, z), instead of the two Sun angles; [] to use the angles
attitude = []

[spacecraft]
# [kg m^2] inertia tensor in the body frame, row by row; symmetric, positive definite.
# Ours: Luna-25's inertia is not published (launch mass 1,750 kg).
inertia_kg_m2 = [700.0, 0.0, 0.0, 0.0, 650.0, 0.0, 0.0, 0.0, 550.0]
# [-] the Sun direction in the inertial frame (fixed)
sun_n = [1.0, 0.0, 0.0]
# [N m] constant disturbance torque, body frame
disturbance_n_m = [0.0, 0.0, 0.0]

[thrusters]
# The default layout: 12 thrusters in six pure couples, +/- torque about each body axis.
# [N] thrust of each thruster
thrust_n = 5.0
# [m] lever arm of each couple's thrusters (a couple gives 2 * thrust * arm)
lever_arm_m = 1.0
# [s] minimum on-time (shortest pulse), at most control.period_s
min_on_time_s = 0.02
# [s] specific impulse, for fuel = impulse / (Isp g0)
isp_s = 220.0
# Instead of the couples: a list of thrusters, each
# [x_m, y_m, z_m, dir_x, dir_y, dir_z, thrust_n, min_on_time_s, isp_s]; [] for the couples.
custom = []

[gyro]
# The angular-rate sensor; the default is ideal.
# [deg/h] constant bias per body axis
bias_deg_h = [0.0, 0.0, 0.0]
# [deg/sqrt(h)] angle random walk (white rate noise), >= 0
arw_deg_sqrt_h = 0.0
# [deg/s] output resolution, >= 0 (0: none)
quantisation_deg_s = 0.0
# [s] sample period, > 0
sample_period_s = 0.1

[control]
# The CSO controller (SPEC section 5; docs/control.md). false: a torque-free body.
enabled = true
# [s] control cycle
period_s = 0.1
# [rad/s] natural frequency of each axis' attitude loop; [-] its damping ratio
bandwidth_rad_s = 0.1
damping = 1.0
# [deg/s] turn-rate limit
rate_limit_deg_s = 1.0
# [deg/s] relay dead band on the rate error; [-] hysteresis: it stops below deadband * (1 - h)
rate_deadband_deg_s = 0.015
hysteresis = 0.67
# [deg/s] rate damping starts when a rate component exceeds enter, ends when all are below exit
rate_damping_enter_deg_s = 1.2
rate_damping_exit_deg_s = 0.8
# [deg/s] search rate when no face is lit, about search_axis_b (perpendicular to the boresight)
search_rate_deg_s = 0.5
search_axis_b = [1.0, 0.0, 0.0]
# [deg] hold starts when the estimated angle to the target is below enter, ends above exit
hold_enter_deg = 1.0
hold_exit_deg = 3.0
# [-] the commanded Sun direction in the body frame (eq. 8): solar panels (-Z) at the Sun
e_target_b = [0.0, 0.0, -1.0]
# Steer by the estimate only when the sensor model fed with it gives back the readings
# (each current within consistency_tolerance * I_max); otherwise by the lit faces' normals.
guard_estimate = true
consistency_tolerance = 0.001

[sim]
# [s] integration step (RK4); a whole number of nanoseconds dividing control.period_s
step_s = 0.1
# [s] the run ends here if it has not succeeded
time_limit_s = 3600.0
# end the run when the success window completes
stop_at_success = true
# [deg] azimuth errors count only where the true off-boresight angle is at least this
phi_err_min_alpha_deg = 5.0
# the run's random seed (gyro noise)
seed = 1

[dispersion]
# The campaign's random cases (SPEC section 6). Every case draws an attitude uniform over all
# rotations and a rate uniform in +/- rate_max_deg_s per axis; with enabled = true also the
# parameters below (1 sigma, normal, unless "max": uniform in [0, max]).
enabled = true
# [deg/s] initial rate bound per axis
rate_max_deg_s = 1.0
# [-] per-face scale-factor error of the sun sensor
sensor_scale_sigma = 0.01
# [x I_max] per-face bias
sensor_bias_sigma = 0.002
# [x I_max] white-noise sigma per reading, uniform in [0, max]
sensor_noise_max = 0.002
# ADC bits, uniform integer in [min, max]; 0 and 0: no ADC
adc_bits_min = 10
adc_bits_max = 14
# [x I_max] readings below this read 0 (not dispersed)
dark_threshold = 0.01
# [deg] sensor mounting misalignment, per axis
sensor_misalignment_sigma_deg = 0.2
# [deg/h] gyro bias per axis
gyro_bias_sigma_deg_h = 1.0
# [deg/sqrt(h)] gyro angle random walk, uniform in [0, max]
gyro_arw_max_deg_sqrt_h = 0.05
# [-] relative error of each principal moment of inertia (the controller keeps the nominal)
inertia_sigma = 0.05
# [-] relative thrust error of each thruster
thrust_sigma = 0.03
# [deg] misalignment of each thruster's direction
thruster_misalignment_sigma_deg = 0.5

[campaign]
# number of cases and the campaign seed; case k draws from (seed, k) alone
cases = 10000
seed = 1

[success]
# SPEC section 5: the true Sun within angle_deg of e_target and every rate component within
# rate_deg_s, for window_s without a break.
angle_deg = 2.0
rate_deg_s = 0.05
window_s = 100.0
)";

std::string Where(const toml::node& node, std::string_view fallback) {
  const toml::source_region& src = node.source();
  if (src.path && src.begin.line > 0) return fmt::format("{}:{}", *src.path, src.begin.line);
  return std::string(fallback);
}

std::string Describe(const toml::node& node) {
  if (node.is_floating_point() || node.is_integer()) return "a number";
  if (node.is_boolean()) return "true or false";
  if (node.is_string()) return "a string";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "a date or time";
}

std::string Show(const toml::node& node) {
  if (const auto* f = node.as_floating_point())
    return fmt::format("{}", f->get());  // shortest form
  if (const auto* array = node.as_array()) {
    std::string out = "[";
    for (const toml::node& item : *array) out += (out.size() > 1 ? ", " : "") + Show(item);
    return out + "]";
  }
  std::ostringstream out;
  if (node.is_table()) {
    out << "{...}";
  } else {
    node.visit([&](const auto& value) { out << value; });
  }
  return out.str();
}

bool Compatible(const toml::node& expected, const toml::node& given) {
  if (expected.is_floating_point()) return given.is_floating_point() || given.is_integer();
  if (const auto* array = expected.as_array()) {
    const auto* given_array = given.as_array();
    if (!given_array) return false;
    if (array->empty()) return true;
    for (const toml::node& item : *given_array) {
      if (!Compatible(*array->get(0), item)) return false;
    }
    return true;
  }
  return expected.type() == given.type();
}

// The value stored under the default's type: integers become floats where floats are due.
void Store(toml::table& parent, std::string_view key, const toml::node& expected,
           const toml::node& given) {
  if (expected.is_floating_point() && given.is_integer()) {
    parent.insert_or_assign(key, static_cast<double>(given.as_integer()->get()));
  } else if (const auto* array = expected.as_array();
             array && !array->empty() && array->get(0)->is_floating_point()) {
    toml::array converted;
    for (const toml::node& item : *given.as_array()) {
      converted.push_back(item.is_integer() ? static_cast<double>(item.as_integer()->get())
                                            : item.as_floating_point()->get());
    }
    parent.insert_or_assign(key, std::move(converted));
  } else {
    given.visit([&](const auto& value) { parent.insert_or_assign(key, value); });
  }
}

std::vector<std::string> LeafKeys(const toml::table& table, const std::string& prefix = "") {
  std::vector<std::string> keys;
  for (const auto& [key, node] : table) {
    const std::string path =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const auto* sub = node.as_table()) {
      auto more = LeafKeys(*sub, path);
      keys.insert(keys.end(), more.begin(), more.end());
    } else {
      keys.push_back(path);
    }
  }
  return keys;
}

class Builder {
 public:
  Builder() : merged_(DefaultTable()) {
    for (const std::string& key : LeafKeys(merged_)) origin_[key] = "default";
  }

  // Applies the leaves of `overlay` below `prefix`; `fallback` names the source when a node
  // carries no line (a --set value).
  void Apply(const toml::table& overlay, const std::string& fallback,
             const std::string& prefix = "") {
    for (const auto& [key, node] : overlay) {
      const std::string path =
          prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      if (const auto* sub = node.as_table(); sub && IsSection(path)) {
        Apply(*sub, fallback, path);
        continue;
      }
      Set(path, node, Where(node, fallback));
    }
  }

  void Set(const std::string& path, const toml::node& node, const std::string& where) {
    const toml::node* expected = merged_.at_path(path).node();
    if (expected == nullptr || origin_.count(path) == 0) {
      throw ConfigError(fmt::format("{}: unknown key '{}'; known keys: {}", where, path,
                                    fmt::join(LeafKeys(DefaultTable()), ", ")));
    }
    if (!Compatible(*expected, node)) {
      throw ConfigError(fmt::format("{}: key '{}' must be {}, got {} ({})", where, path,
                                    Describe(*expected), Describe(node), Show(node)));
    }
    const std::size_t dot = path.rfind('.');
    toml::table* parent =
        dot == std::string::npos ? &merged_ : merged_.at_path(path.substr(0, dot)).as_table();
    Store(*parent, dot == std::string::npos ? path : path.substr(dot + 1), *expected, node);
    origin_[path] = where;
  }

  double Number(const std::string& path) const {
    return merged_.at_path(path).value<double>().value();
  }
  std::string String(const std::string& path) const {
    return merged_.at_path(path).value<std::string>().value();
  }
  bool Bool(const std::string& path) const { return merged_.at_path(path).value<bool>().value(); }
  std::int64_t Integer(const std::string& path) const {
    return merged_.at_path(path).value<std::int64_t>().value();
  }
  // An array of numbers; `count` > 0 demands exactly that many (an error names the key).
  std::vector<double> Numbers(const std::string& path, std::size_t count = 0) const {
    std::vector<double> out;
    for (const toml::node& item : *merged_.at_path(path).as_array())
      out.push_back(item.value<double>().value());
    if (count > 0 && out.size() != count) {
      throw ConfigError(fmt::format("{}: key '{}' must be an array of {} numbers, got {}",
                                    Origin(path), path, count, out.size()));
    }
    return out;
  }
  Eigen::Vector3d Vector3(const std::string& path) const {
    const auto v = Numbers(path, 3);
    return {v[0], v[1], v[2]};
  }
  Eigen::Matrix3d Matrix3(const std::string& path) const {
    const auto v = Numbers(path, 9);
    Eigen::Matrix3d m;
    m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    return m;
  }
  // An array of arrays of `count` numbers each.
  std::vector<std::vector<double>> Rows(const std::string& path, std::size_t count) const {
    std::vector<std::vector<double>> rows;
    for (const toml::node& row : *merged_.at_path(path).as_array()) {
      const toml::array* items = row.as_array();
      std::vector<double> values;
      if (items != nullptr) {
        for (const toml::node& item : *items) {
          if (auto v = item.value<double>()) values.push_back(*v);
        }
      }
      if (items == nullptr || values.size() != count || items->size() != count) {
        throw ConfigError(fmt::format("{}: key '{}' must list arrays of {} numbers each",
                                      Origin(path), path, count));
      }
      rows.push_back(values);
    }
    return rows;
  }
  const std::string& Origin(const std::string& path) const { return origin_.at(path); }

  std::vector<ResolvedKey> Resolved() const {
    std::vector<ResolvedKey> resolved;
    for (const std::string& key : LeafKeys(DefaultTable())) {
      resolved.push_back({key, Show(*merged_.at_path(key).node()), origin_.at(key)});
    }
    return resolved;
  }

 private:
  static const toml::table& DefaultTable() {
    static const toml::table table = toml::parse(kDefaultToml, std::string_view("default"));
    return table;
  }
  bool IsSection(const std::string& path) const {
    const toml::node* node = DefaultTable().at_path(path).node();
    return node != nullptr && node->is_table();
  }

  toml::table merged_;
  std::map<std::string, std::string> origin_;
};

// "key=value" → the value as TOML, or as a string when it is not valid TOML.
void ApplySet(Builder& builder, const std::string& setting) {
  const std::size_t eq = setting.find('=');
  const std::string where = fmt::format("--set '{}'", setting);
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(fmt::format("{}: expected key=value, e.g. --set sensor.beta_deg=60", where));
  }
  std::string key = setting.substr(0, eq);
  std::string value = setting.substr(eq + 1);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  while (!key.empty() && key.front() == ' ') key.erase(key.begin());
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // a bare word: a string
  }
  if (parsed.size() != 1 || !parsed.contains("v")) parsed = toml::table{{"v", value}};
  builder.Set(key, *parsed.get("v"), where);
}

// Runs `fn`; a ParameterError it throws becomes a ConfigError naming the key (`section`.field,
// unless `keys` maps the field elsewhere) and where its value came from.
template <typename Fn>
void WithOrigin(const Builder& builder, const std::string& section, Fn&& fn,
                const std::map<std::string, std::string>& keys = {}) {
  try {
    fn();
  } catch (const ParameterError& error) {
    const auto mapped = keys.find(error.field());
    const std::string key = mapped != keys.end() ? mapped->second : section + "." + error.field();
    throw ConfigError(fmt::format("{}: {} = {} is not allowed: {}", builder.Origin(key), key,
                                  error.value(), error.allowed()));
  }
}

void ReadScenario(const Builder& b, Config* config) {
  sim::Scenario& s = config->scenario;
  const double deg = DegToRad(1.0);
  s.sensor = config->sensor;
  s.estimator_name = config->estimator_name;

  s.control.R_BS = b.Matrix3("sensor.r_bs");
  s.control.period_s = b.Number("control.period_s");
  s.control.bandwidth_rad_s = b.Number("control.bandwidth_rad_s");
  s.control.damping = b.Number("control.damping");
  s.control.rate_limit_rad_s = b.Number("control.rate_limit_deg_s") * deg;
  s.control.rate_deadband_rad_s = b.Number("control.rate_deadband_deg_s") * deg;
  s.control.hysteresis = b.Number("control.hysteresis");
  s.control.rate_damping_enter_rad_s = b.Number("control.rate_damping_enter_deg_s") * deg;
  s.control.rate_damping_exit_rad_s = b.Number("control.rate_damping_exit_deg_s") * deg;
  s.control.search_rate_rad_s = b.Number("control.search_rate_deg_s") * deg;
  s.control.search_axis_B = b.Vector3("control.search_axis_b");
  s.control.hold_enter_rad = b.Number("control.hold_enter_deg") * deg;
  s.control.hold_exit_rad = b.Number("control.hold_exit_deg") * deg;
  s.control.e_target_B = b.Vector3("control.e_target_b");
  WithOrigin(b, "control", [&] { control::ValidateControllerParams(s.control); },
             {{"r_bs", "sensor.r_bs"}});
  s.control_enabled = b.Bool("control.enabled");
  s.guard_estimate = b.Bool("control.guard_estimate");
  s.consistency_tolerance = b.Number("control.consistency_tolerance");

  s.inertia_kg_m2 = b.Matrix3("spacecraft.inertia_kg_m2");
  WithOrigin(b, "spacecraft", [&] { dynamics::RigidBody check(s.inertia_kg_m2); });
  s.sun_N = b.Vector3("spacecraft.sun_n");
  s.disturbance_B = b.Vector3("spacecraft.disturbance_n_m");

  const auto custom = b.Rows("thrusters.custom", 9);
  if (custom.empty()) {
    // The couples' four numbers, each checked against its own key and origin.
    const auto positive = [&](const char* key, bool allow_zero, const char* allowed) {
      const double v = b.Number(key);
      if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0)) {
        throw ConfigError(
            fmt::format("{}: {} = {} is not allowed: {}", b.Origin(key), key, v, allowed));
      }
      return v;
    };
    s.thrusters = dynamics::CouplesLayout(
        positive("thrusters.thrust_n", false, "a finite thrust > 0 in N"),
        positive("thrusters.lever_arm_m", false, "a finite arm > 0 in m"),
        positive("thrusters.min_on_time_s", true, "a finite time >= 0 in s"),
        positive("thrusters.isp_s", false, "a finite specific impulse > 0 in s"));
  } else {
    s.thrusters.clear();
    for (const auto& r : custom) {
      s.thrusters.push_back({{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, r[6], r[7], r[8]});
    }
    try {
      dynamics::ThrusterSet check(s.thrusters);
    } catch (const ParameterError& error) {
      throw ConfigError(fmt::format("{}: thrusters.custom: {} is not allowed: {}",
                                    b.Origin("thrusters.custom"), error.value(), error.allowed()));
    }
  }

  s.gyro.bias_rad_s = b.Vector3("gyro.bias_deg_h") * (deg / 3600.0);
  s.gyro.arw_rad_sqrt_s = b.Number("gyro.arw_deg_sqrt_h") * (deg / 60.0);
  s.gyro.quantum_rad_s = b.Number("gyro.quantisation_deg_s") * deg;
  s.gyro.sample_period_s = b.Number("gyro.sample_period_s");
  WithOrigin(b, "gyro", [&] { dynamics::ValidateGyroParams(s.gyro); });

  s.step_s = b.Number("sim.step_s");
  s.time_limit_s = b.Number("sim.time_limit_s");
  s.stop_at_success = b.Bool("sim.stop_at_success");
  s.phi_err_min_alpha_rad = b.Number("sim.phi_err_min_alpha_deg") * deg;
  s.seed = static_cast<std::uint64_t>(b.Integer("sim.seed"));
  s.success.angle_rad = b.Number("success.angle_deg") * deg;
  s.success.rate_rad_s = b.Number("success.rate_deg_s") * deg;
  s.success.window_s = b.Number("success.window_s");

  const Eigen::Vector3d rate = b.Vector3("initial.rate_deg_s");
  s.w_NB_B = rate * deg;
  const auto attitude = b.Numbers("initial.attitude");
  if (attitude.empty()) {
    const double alpha_deg = b.Number("initial.sun_alpha_deg");
    const double phi_deg = b.Number("initial.sun_phi_deg");
    if (!std::isfinite(alpha_deg) || alpha_deg < 0.0 || alpha_deg > 180.0) {
      throw ConfigError(fmt::format(
          "{}: initial.sun_alpha_deg = {} is not allowed: an angle in deg, 0 <= alpha <= 180",
          b.Origin("initial.sun_alpha_deg"), alpha_deg));
    }
    if (!std::isfinite(phi_deg)) {
      throw ConfigError(
          fmt::format("{}: initial.sun_phi_deg = {} is not allowed: a finite angle in deg",
                      b.Origin("initial.sun_phi_deg"), phi_deg));
    }
    s.q_NB = sim::AttitudeFromSunAngles(alpha_deg * deg, phi_deg * deg, s.control.R_BS,
                                        s.sun_N.normalized());
  } else {
    const Eigen::Vector4d q(
        attitude.size() == 4 ? attitude[1] : 0.0, attitude.size() == 4 ? attitude[2] : 0.0,
        attitude.size() == 4 ? attitude[3] : 0.0, attitude.size() == 4 ? attitude[0] : 0.0);
    if (attitude.size() != 4 || !q.allFinite() || !(q.norm() > 0.0)) {
      throw ConfigError(fmt::format(
          "{}: initial.attitude is not allowed: [] or four finite numbers w, x, y, z, not all zero",
          b.Origin("initial.attitude")));
    }
    s.q_NB.coeffs() = q.normalized();  // Eigen's coefficient order is (x, y, z, w)
  }
  campaign::DispersionParams& d = config->dispersion;
  d.enabled = b.Bool("dispersion.enabled");
  d.rate_max_rad_s = b.Number("dispersion.rate_max_deg_s") * deg;
  d.sensor_scale_sigma = b.Number("dispersion.sensor_scale_sigma");
  d.sensor_bias_sigma = b.Number("dispersion.sensor_bias_sigma");
  d.sensor_noise_max = b.Number("dispersion.sensor_noise_max");
  d.adc_bits_min = static_cast<int>(b.Integer("dispersion.adc_bits_min"));
  d.adc_bits_max = static_cast<int>(b.Integer("dispersion.adc_bits_max"));
  d.dark_threshold = b.Number("dispersion.dark_threshold");
  d.sensor_misalignment_sigma_rad = b.Number("dispersion.sensor_misalignment_sigma_deg") * deg;
  d.gyro_bias_sigma_rad_s = b.Number("dispersion.gyro_bias_sigma_deg_h") * (deg / 3600.0);
  d.gyro_arw_max_rad_sqrt_s = b.Number("dispersion.gyro_arw_max_deg_sqrt_h") * (deg / 60.0);
  d.inertia_sigma = b.Number("dispersion.inertia_sigma");
  d.thrust_sigma = b.Number("dispersion.thrust_sigma");
  d.thruster_misalignment_sigma_rad = b.Number("dispersion.thruster_misalignment_sigma_deg") * deg;
  WithOrigin(b, "dispersion", [&] { campaign::ValidateDispersion(d); });
  config->cases = b.Integer("campaign.cases");
  if (config->cases < 1 || config->cases > 100000000) {
    throw ConfigError(fmt::format("{}: campaign.cases = {} is not allowed: an integer 1..100000000",
                                  b.Origin("campaign.cases"), config->cases));
  }
  config->campaign_seed = static_cast<std::uint64_t>(b.Integer("campaign.seed"));

  WithOrigin(b, "sim", [&] { sim::ValidateScenario(s); },
             {{"angle_deg", "success.angle_deg"},
              {"rate_deg_s", "success.rate_deg_s"},
              {"window_s", "success.window_s"},
              {"disturbance_n_m", "spacecraft.disturbance_n_m"},
              {"sun_n", "spacecraft.sun_n"},
              {"initial_rate_deg_s", "initial.rate_deg_s"},
              {"consistency_tolerance", "control.consistency_tolerance"},
              {"min_on_time_s", "thrusters.min_on_time_s"}});
}

}  // namespace

std::string_view DefaultConfigToml() { return kDefaultToml; }

namespace {

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

}  // namespace

ConfigError::ConfigError(const std::string& message) : std::runtime_error(OneLine(message)) {}

Config LoadConfig(const std::optional<std::string>& path, const std::vector<std::string>& sets) {
  if (!path) return ParseConfig(std::nullopt, "", sets);
  std::ifstream file(*path);
  if (!file) throw ConfigError(fmt::format("--config {}: cannot read the file", *path));
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw ConfigError(fmt::format("--config {}: cannot read the file", *path));
  return ParseConfig(text.str(), *path, sets);
}

Config ParseConfig(const std::optional<std::string_view>& text, std::string_view source,
                   const std::vector<std::string>& sets) {
  Builder builder;
  if (text) {
    const std::string name(source);
    toml::table table;
    try {
      table = toml::parse(*text, name);
    } catch (const toml::parse_error& error) {
      throw ConfigError(
          fmt::format("{}:{}: {}", name, error.source().begin.line, error.description()));
    }
    builder.Apply(table, name);
  }
  for (const std::string& setting : sets) ApplySet(builder, setting);

  Config config;
  config.sensor = {.beta = DegToRad(builder.Number("sensor.beta_deg")),
                   .alpha_m = DegToRad(builder.Number("sensor.alpha_m_deg")),
                   .eps_pr = DegToRad(builder.Number("sensor.eps_pr_deg")),
                   .i_max = builder.Number("sensor.i_max")};
  WithOrigin(builder, "sensor", [&] { sensor::ValidatePyramidSensorParams(config.sensor); });
  config.estimator_name = builder.String("estimator.name");
  config.resolved = builder.Resolved();
  ReadScenario(builder, &config);
  try {
    estimation::ValidateEstimatorName(config.estimator_name);
  } catch (const ParameterError& error) {
    throw ConfigError(fmt::format("{}: estimator.name = {} is not allowed: {}",
                                  builder.Origin("estimator.name"), error.value(),
                                  error.allowed()));
  }
  const double min_eps_pr = sensor::MinEpsPrWithoutSingleFace(config.sensor.beta);
  if (config.sensor.eps_pr < min_eps_pr) {
    config.warnings.push_back(fmt::format(
        "sensor.eps_pr_deg = {} is below arccos(cos alpha_gr * cos beta) = {:.4f} deg: a single "
        "lit face, and so recovery errors, appear below alpha_gr = {:.4f} deg",
        RadToDeg(config.sensor.eps_pr), RadToDeg(min_eps_pr),
        RadToDeg(sensor::AlphaGr(config.sensor.beta))));
  }
  return config;
}

}  // namespace heliotrope::io

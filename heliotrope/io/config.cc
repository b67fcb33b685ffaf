#include "heliotrope/io/config.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/dynamics/rigid_body.h"
#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::io {
namespace {

// Keep every key documented with its unit: this text is what `heliotrope config` prints.
constexpr std::string_view kDefaultToml =
    R"(# heliotrope configuration. Print it with `heliotrope config`, edit a copy, pass it with
# --config FILE, and override single keys with --set key=value.
# A file is a regular file of at most 4 MiB; keys have at most 16 dotted parts, arrays and
# inline tables nest at most 16 deep; integers are 64-bit, numbers doubles.

[sensor]
# The four-cell pyramid sun sensor (docs/specification.md section 2; the paper's eqs. 1-6).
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
# time), "wls" (weighted least squares baseline) or "paper" (docs/specification.md section 3, the paper's).
name = "tracking"

[initial]
# The state at the start of `heliotrope simulate` (the default test turn, docs/specification.md section 5).
# [deg] where the Sun is first seen in the sensor frame: off-boresight angle, 0..180
sun_alpha_deg = 85.0
# [deg] ... and its azimuth from +Y towards +Z, any finite angle
sun_phi_deg = 30.0
# [deg/s] initial body rate, body frame (x, y, z), each within +/- 360
rate_deg_s = [0.05, -0.03, 0.02]
# [-] initial attitude q_NB as (w, x, y, z), instead of the two Sun angles; [] to use the angles.
# Four finite numbers, not all zero (normalised).
attitude = []

[spacecraft]
# [kg m^2] inertia tensor in the body frame, row by row; symmetric, positive definite.
# Ours: Luna-25's inertia is not published (launch mass 1,750 kg).
inertia_kg_m2 = [700.0, 0.0, 0.0, 0.0, 650.0, 0.0, 0.0, 0.0, 550.0]
# [-] the Sun direction in the inertial frame (fixed); finite, not zero (normalised)
sun_n = [1.0, 0.0, 0.0]
# [N m] constant disturbance torque, body frame; finite
disturbance_n_m = [0.0, 0.0, 0.0]

[thrusters]
# The default layout: 12 thrusters in six pure couples, +/- torque about each body axis.
# [N] thrust of each thruster, 0 < thrust_n <= 1e6
thrust_n = 5.0
# [m] lever arm of each couple's thrusters (a couple gives 2 * thrust * arm), 0 < lever_arm_m <= 1e3
lever_arm_m = 1.0
# [s] minimum on-time (shortest pulse), 0 <= min_on_time_s <= control.period_s
min_on_time_s = 0.02
# [s] specific impulse, for fuel = impulse / (Isp g0), > 0
isp_s = 220.0
# Instead of the couples: a list of up to 24 thrusters, each
# [x_m, y_m, z_m, dir_x, dir_y, dir_z, thrust_n, min_on_time_s, isp_s] (coordinates within
# +/- 1e3 m, the other numbers as above), with torque about each signed body axis; [] for the
# couples.
custom = []

[gyro]
# The angular-rate sensor; the default is ideal.
# [deg/h] constant bias per body axis, finite
bias_deg_h = [0.0, 0.0, 0.0]
# [deg/sqrt(h)] angle random walk (white rate noise), >= 0
arw_deg_sqrt_h = 0.0
# [deg/s] output resolution, >= 0 (0: none)
quantisation_deg_s = 0.0
# [s] sample period, 0 < sample_period_s <= 1e7
sample_period_s = 0.1

[control]
# The CSO controller (docs/specification.md section 5; docs/control.md). false: a torque-free body.
enabled = true
# [s] control cycle, 0 < period_s <= 1e7
period_s = 0.1
# [rad/s] natural frequency of each axis' attitude loop; [-] its damping ratio; both > 0
bandwidth_rad_s = 0.1
damping = 1.0
# [deg/s] turn-rate limit, > 0
rate_limit_deg_s = 1.0
# [deg/s] relay dead band on the rate error, > 0; [-] hysteresis, 0 <= h < 1: the relay
# stops below deadband * (1 - h)
rate_deadband_deg_s = 0.015
hysteresis = 0.67
# [deg/s] rate damping starts when a rate component exceeds enter, ends when all are below
# exit; 0 < exit <= enter
rate_damping_enter_deg_s = 1.2
rate_damping_exit_deg_s = 0.8
# [deg/s] search rate when no face is lit (> 0), about search_axis_b (not zero, perpendicular
# to the boresight)
search_rate_deg_s = 0.5
search_axis_b = [1.0, 0.0, 0.0]
# [deg] hold starts when the estimated angle to the target is below enter, ends above exit;
# 0 < enter <= exit <= 180
hold_enter_deg = 1.0
hold_exit_deg = 3.0
# [-] the commanded Sun direction in the body frame (eq. 8): solar panels (-Z) at the Sun;
# finite, not zero (normalised)
e_target_b = [0.0, 0.0, -1.0]
# Steer by the estimate only when the sensor model fed with it gives back the readings
# (each current within consistency_tolerance * I_max, > 0); otherwise by the lit faces' normals.
guard_estimate = true
consistency_tolerance = 0.001

[sim]
# [s] integration step (RK4); a whole number of nanoseconds dividing control.period_s
step_s = 0.1
# [s] the run ends here if it has not succeeded, 0 < time_limit_s <= 1e7
time_limit_s = 3600.0
# end the run when the success window completes
stop_at_success = true
# [deg] azimuth errors count only where the true off-boresight angle is at least this, 0..180
phi_err_min_alpha_deg = 5.0
# the run's random seed (gyro noise), an integer >= 0
seed = 1

[dispersion]
# The campaign's random cases (docs/specification.md section 6). Every case draws an attitude uniform over all
# rotations and a rate uniform in +/- rate_max_deg_s per axis; with enabled = true also the
# parameters below (1 sigma, normal, unless "max": uniform in [0, max]).
enabled = true
# Every value is finite and >= 0.
# [deg/s] initial rate bound per axis, at most 360
rate_max_deg_s = 1.0
# [-] per-face scale-factor error of the sun sensor, below 0.3
sensor_scale_sigma = 0.01
# [x I_max] per-face bias, at most 1
sensor_bias_sigma = 0.002
# [x I_max] white-noise sigma per reading, uniform in [0, max]; at most 1
sensor_noise_max = 0.002
# ADC bits, uniform integer in [min, max], 0 <= min <= max <= 24; 0 and 0: no ADC
adc_bits_min = 10
adc_bits_max = 14
# [x I_max] readings below this read 0 (not dispersed), below 1
dark_threshold = 0.01
# [deg] sensor mounting misalignment, per axis, at most 180
sensor_misalignment_sigma_deg = 0.2
# [deg/h] gyro bias per axis
gyro_bias_sigma_deg_h = 1.0
# [deg/sqrt(h)] gyro angle random walk, uniform in [0, max]
gyro_arw_max_deg_sqrt_h = 0.05
# [-] relative error of each principal moment of inertia (the controller keeps the nominal),
# below 0.3
inertia_sigma = 0.05
# [-] relative thrust error of each thruster
thrust_sigma = 0.03
# [deg] misalignment of each thruster's direction, at most 30 (above about 5 some cases have
# no thruster whose torque is within 25 deg of an axis: they fail with that reason)
thruster_misalignment_sigma_deg = 0.5

[campaign]
# number of cases, 1..100000000, and the campaign seed, an integer >= 0; case k draws from
# (seed, k) alone
cases = 10000
seed = 1

[success]
# docs/specification.md section 5: the true Sun within angle_deg of e_target and every rate component within
# rate_deg_s, for window_s without a break: 0 < angle_deg <= 180, rate_deg_s > 0,
# 0 <= window_s <= 1e7.
angle_deg = 2.0
rate_deg_s = 0.05
window_s = 100.0
)";

// ---- What the parser is never given ------------------------------------------------------
// One pass over the text, before toml++ sees it: keys of more than kMaxKeyParts parts and
// arrays or inline tables nested more than kMaxNesting deep are refused (toml++ recurses on
// them: a key of 50,000 parts ran off the end of the stack), and so are numbers that no
// double or 64-bit integer holds (toml++ says only "could not be interpreted"). The pass
// knows TOML's comments and its four kinds of string, whose dots and brackets do not count.

struct TextProblem {
  int line = 0;      ///< 1-based line of the text
  std::string key;   ///< the key the problem is in, as written ("" for a limit)
  std::string what;  ///< "... is not allowed: ..."
};

std::string TooBig(std::string_view what, std::size_t bytes) {
  return fmt::format("{} is {} bytes; a configuration may have at most {} bytes (4 MiB)", what,
                     bytes, kMaxConfigBytes);
}

// Where the string opening at `i` ends (one past its closing quote, or its line's end for a
// one-line string left open: TOML ends it there too); counts the lines it spans.
std::size_t SkipString(std::string_view t, std::size_t i, int* line) {
  const char quote = t[i];
  const bool basic = quote == '"';
  if (t.substr(i, 3) == std::string_view(basic ? R"(""")" : "'''")) {
    for (i += 3; i < t.size(); ++i) {
      if (basic && t[i] == '\\') {
        if (i + 1 < t.size() && t[i + 1] == '\n') ++*line;
        ++i;
      } else if (t[i] == '\n') {
        ++*line;
      } else if (t[i] == quote && t.substr(i, 3) == std::string_view(basic ? R"(""")" : "'''")) {
        // The closing delimiter is the last three quotes of the run ("""a"""" is 'a"').
        while (i < t.size() && t[i] == quote) ++i;
        return i;
      }
    }
    return t.size();
  }
  for (++i; i < t.size() && t[i] != '\n'; ++i) {
    if (t[i] == quote) return i + 1;
    if (basic && t[i] == '\\' && i + 1 < t.size() && t[i + 1] != '\n') ++i;
  }
  return i;
}

// Why the value token `token` (a number as TOML writes it, or anything else) cannot be
// read, or "" when it can or is not a number.
std::string OutOfRange(std::string_view token) {
  std::string s;
  for (char c : token) {
    if (c != '_') s += c;
  }
  if (!s.empty() && s.front() == '+') s.erase(s.begin());
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  const std::size_t sign = !s.empty() && s.front() == '-' ? 1 : 0;
  if (s.size() > sign && s.find_first_not_of("0123456789", sign) == std::string::npos) {
    std::int64_t integer = 0;
    if (std::from_chars(begin, end, integer).ec != std::errc::result_out_of_range) return "";
    return fmt::format(
        "{} is not allowed: out of range; integers are {}..{} (write a larger number as a "
        "float, 1e20)",
        Shorten(token), std::numeric_limits<std::int64_t>::min(),
        std::numeric_limits<std::int64_t>::max());
  }
  double number = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, number);
  if (ptr != end || ec != std::errc::result_out_of_range) return "";
  // Out of range is too large or too small (which TOML reads as 0): the decimal exponent of
  // the leading digit tells which.
  const std::size_t e = std::min(s.find_first_of("eE"), s.size());
  const std::string_view mantissa = std::string_view(s).substr(sign, e - sign);
  const std::size_t point = std::min(mantissa.find('.'), mantissa.size());
  const std::size_t first = mantissa.find_first_of("123456789");
  if (first == std::string_view::npos) return "";
  long order = first < point ? static_cast<long>(point - first) : -static_cast<long>(first - point);
  if (e < s.size()) {
    std::string_view exponent = std::string_view(s).substr(e + 1);
    if (!exponent.empty() && exponent.front() == '+') exponent.remove_prefix(1);
    constexpr long kHuge = 1L << 40;  // beyond any double's exponent, far from overflow
    long value = 0;
    if (std::from_chars(exponent.data(), exponent.data() + exponent.size(), value).ec ==
        std::errc::result_out_of_range) {
      value = exponent.front() == '-' ? -kHuge : kHuge;
    }
    order += std::clamp(value, -kHuge, kHuge);
  }
  if (order <= 0) return "";
  return fmt::format("{} is not allowed: out of range; a number is at most {} in magnitude",
                     Shorten(token), std::numeric_limits<double>::max());
}

// The first problem of the TOML text `t`, if any.
std::optional<TextProblem> ScreenToml(std::string_view t) {
  int line = 1;
  std::array<char, kMaxNesting> brackets{};  // the open arrays '[' and inline tables '{'
  int depth = 0;
  bool line_start = true;   // nothing but blanks yet on this line
  bool expect_key = false;  // just after an inline table's '{' or ','
  bool in_key = false, in_header = false;
  int parts = 0;
  std::size_t key_begin = 0;
  std::string table, key;  // the last [table] and top-level key, as written
  const auto name = [&] { return table.empty() || key.empty() ? key : table + "." + key; };
  const auto trimmed = [&](std::size_t begin, std::size_t end) {
    std::string_view s = t.substr(begin, end - begin);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return Shorten(s);
  };
  std::size_t i = 0;
  while (i < t.size()) {
    const char c = t[i];
    if (c == '\n') {
      ++line;
      ++i;
      if (depth == 0) {
        line_start = true;
        in_key = in_header = false;
      }
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '#') {
      while (i < t.size() && t[i] != '\n') ++i;
      continue;
    }
    if (!in_key && depth == 0 && line_start && c == '[') {  // [table] or [[array of tables]]
      i += t.substr(i, 2) == "[[" ? 2 : 1;
      in_key = in_header = true;
      parts = 1;
      key_begin = i;
      line_start = false;
      continue;
    }
    const bool key_char = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                          c == '"' || c == '\'';
    if (!in_key && key_char && ((depth == 0 && line_start) || (depth > 0 && expect_key))) {
      in_key = true;  // a key starts here: bare, quoted or dotted
      parts = 1;
      key_begin = i;
    }
    line_start = expect_key = false;
    if (c == '"' || c == '\'') {
      i = SkipString(t, i, &line);
      continue;
    }
    if (in_key) {
      if (c == '.' && ++parts > kMaxKeyParts) {
        return TextProblem{line, "",
                           fmt::format("a key or table name of more than {} dotted parts is not "
                                       "allowed: at most {} (the configuration's keys have two: "
                                       "table.key)",
                                       kMaxKeyParts, kMaxKeyParts)};
      }
      if ((c == '=' && !in_header) || (c == ']' && in_header)) {
        if (in_header) {
          table = trimmed(key_begin, i);
          key.clear();
          i += t.substr(i, 2) == "]]" ? 2 : 1;
        } else {
          if (depth == 0) key = trimmed(key_begin, i);
          ++i;
        }
        in_key = in_header = false;
        continue;
      }
      ++i;
      continue;
    }
    if (c == '[' || c == '{') {
      if (depth == kMaxNesting) {
        return TextProblem{line, "",
                           fmt::format("arrays and inline tables nested more than {} deep are "
                                       "not allowed: at most {} (the configuration's deepest, "
                                       "thrusters.custom, is two deep)",
                                       kMaxNesting, kMaxNesting)};
      }
      brackets[static_cast<std::size_t>(depth++)] = c;
      expect_key = c == '{';
      ++i;
      continue;
    }
    if (c == ']' || c == '}') {
      depth = std::max(depth - 1, 0);
      ++i;
      continue;
    }
    if (c == ',') {
      expect_key = depth > 0 && brackets[static_cast<std::size_t>(depth - 1)] == '{';
      ++i;
      continue;
    }
    // A value: a number, boolean, date or time (or a mistake), up to its delimiter.
    const std::size_t end = std::min(t.find_first_of(" \t\r\n,[]{}#=\"'", i), t.size());
    if (std::string why = OutOfRange(t.substr(i, end - i)); !why.empty()) {
      return TextProblem{line, name(), why};
    }
    i = std::max(end, i + 1);
  }
  return std::nullopt;
}

// Throws, for the first problem of `text`, "WHERE: KEY: WHAT" (WHERE = `where(line)`, KEY
// `key` if given, else the problem's key if any).
template <typename Where>
void CheckText(std::string_view text, Where where, const std::string& key = "") {
  if (const auto problem = ScreenToml(text)) {
    const std::string& named = key.empty() || problem->key.empty() ? problem->key : key;
    throw ConfigError(fmt::format("{}: {}{}", where(problem->line),
                                  named.empty() ? "" : named + ": ", problem->what));
  }
}

// What the items of an array whose default is empty must look like (the default document
// alone cannot say).
const toml::array* ElementSchema(const std::string& path) {
  static const toml::table table = toml::parse(R"("initial.attitude" = [0.0]
"thrusters.custom" = [[0.0]]
)");
  return table[path].as_array();
}

const toml::table& DefaultTable() {
  static const toml::table table = toml::parse(kDefaultToml, std::string_view("default"));
  return table;
}

// The key's default, as the schema: an empty array replaced by its element schema.
const toml::node& Schema(const std::string& path, const toml::node& expected) {
  if (const auto* array = expected.as_array(); array && array->empty()) {
    if (const toml::array* schema = ElementSchema(path)) return *schema;
    throw std::logic_error("config: the default array '" + path + "' has no element schema");
  }
  return expected;
}

std::string Where(const toml::node& node, std::string_view fallback) {
  const toml::source_region& src = node.source();
  if (src.path && src.begin.line > 0) return fmt::format("{}:{}", *src.path, src.begin.line);
  return std::string(fallback);
}

// "an integer", "an array of numbers", ...; `items` gives the plural for array elements;
// `deep` = false leaves an array's items unnamed (a given array may mix types).
std::string Describe(const toml::node& node, bool items = false, bool deep = true) {
  const auto pick = [&](const char* one, const char* many) { return items ? many : one; };
  if (node.is_integer()) return pick("an integer", "integers");
  if (node.is_floating_point()) return pick("a number", "numbers");
  if (node.is_boolean()) return pick("true or false", "booleans");
  if (node.is_string()) return pick("a string", "strings");
  if (const auto* array = node.as_array()) {
    const std::string what = pick("an array", "arrays");
    return array->empty() || !deep ? what : what + " of " + Describe(*array->get(0), true);
  }
  if (node.is_table()) return pick("a table", "tables");
  return pick("a date or time", "dates or times");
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

// A value as error messages echo it: cut by Shorten (a --set value may be megabytes); a
// string cut inside its quotes.
std::string Echo(const toml::node& node) {
  if (const auto* text = node.as_string()) return Show(toml::value(Shorten(text->get())));
  return Shorten(Show(node));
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

// The value stored under the schema's type: integers become floats where floats are due.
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

// The names directly in `table`.
std::vector<std::string> Names(const toml::table& table) {
  std::vector<std::string> names;
  for (const auto& [key, node] : table) names.emplace_back(key.str());
  return names;
}

// What may stand where the unknown key `path` stands: its table's keys, or the tables.
std::string KnownNear(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  if (dot != std::string::npos) {
    const std::string parent = path.substr(0, dot);
    if (const toml::table* table = DefaultTable().at_path(parent).as_table()) {
      return fmt::format("the keys of [{}] are {}", parent, fmt::join(Names(*table), ", "));
    }
  }
  return fmt::format("the tables are {} (see `heliotrope config`)",
                     fmt::join(Names(DefaultTable()), ", "));
}

class Builder {
 public:
  Builder() : merged_(DefaultTable()) {
    for (const std::string& key : LeafKeys(merged_)) origin_[key] = where_[key] = "default";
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
      const std::string where = Where(node, fallback);
      Set(path, node, where, where);
    }
  }

  // Sets `path` from `origin` ("FILE:LINE", "--set 'key=value'"), which messages show as
  // `where` (a --set argument cut by Shorten).
  void Set(const std::string& path, const toml::node& node, const std::string& origin,
           const std::string& where) {
    const toml::node* expected = DefaultTable().at_path(path).node();
    if (expected != nullptr && expected->is_table() && !path.empty()) {
      throw ConfigError(fmt::format(
          "{}: '{}' (= {}) is a table, not a key: set one of its keys, {}.{}", where, path,
          Echo(node), path, fmt::join(Names(*expected->as_table()), ", " + path + ".")));
    }
    if (expected == nullptr || origin_.count(path) == 0) {
      if (node.is_table()) {
        throw ConfigError(fmt::format("{}: unknown key '{}' (a table); {}", where, Shorten(path),
                                      KnownNear(path)));
      }
      throw ConfigError(fmt::format("{}: unknown key '{}' (= {}); {}", where, Shorten(path),
                                    Echo(node), KnownNear(path)));
    }
    const toml::node& schema = Schema(path, *expected);
    if (!Compatible(schema, node)) {
      throw ConfigError(fmt::format("{}: key '{}' must be {}, got {} ({})", where, path,
                                    Describe(schema), Describe(node, false, false), Echo(node)));
    }
    const std::size_t dot = path.rfind('.');
    toml::table* parent =
        dot == std::string::npos ? &merged_ : merged_.at_path(path.substr(0, dot)).as_table();
    Store(*parent, dot == std::string::npos ? path : path.substr(dot + 1), schema, node);
    origin_[path] = origin;
    where_[path] = where;
  }

  bool Has(const std::string& path) const { return origin_.count(path) > 0; }
  // Where the key's value came from, as messages show it; "configuration" for a name that is
  // not a key.
  std::string Origin(const std::string& path) const {
    const auto it = where_.find(path);
    return it == where_.end() ? std::string("configuration") : it->second;
  }
  // The key's value as `heliotrope config` prints it, and as error messages echo it.
  std::string Shown(const std::string& path) const { return Show(*merged_.at_path(path).node()); }
  std::string Echoed(const std::string& path) const { return Echo(*merged_.at_path(path).node()); }

  // Throws "ORIGIN: key = VALUE is not allowed: ALLOWED".
  // A float, or an integer as the nearest double: toml++'s value<double>() refuses an
  // integer that a double cannot hold exactly (4444444444444444220, found by fuzzing).
  double AsNumber(const toml::node& node, const std::string& path) const {
    if (const auto* f = node.as_floating_point()) return f->get();
    if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
    Fail(path, "a number");
  }

  [[noreturn]] void Fail(const std::string& path, const std::string& allowed) const {
    throw ConfigError(
        fmt::format("{}: {} = {} is not allowed: {}", Origin(path), path, Echoed(path), allowed));
  }

  double Number(const std::string& path) const {
    return AsNumber(*merged_.at_path(path).node(), path);
  }
  // A number in [lo, hi] (ends excluded where open); `allowed` is the message.
  double NumberIn(const std::string& path, double lo, double hi, bool lo_open, bool hi_open,
                  const std::string& allowed) const {
    const double v = Number(path);
    const bool ok =
        std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) Fail(path, allowed);
    return v;
  }
  std::string String(const std::string& path) const {
    return merged_.at_path(path).value<std::string>().value();
  }
  bool Bool(const std::string& path) const { return merged_.at_path(path).value<bool>().value(); }
  std::int64_t Integer(const std::string& path) const {
    return merged_.at_path(path).value<std::int64_t>().value();
  }
  std::int64_t IntegerIn(const std::string& path, std::int64_t lo, std::int64_t hi,
                         const std::string& allowed) const {
    const std::int64_t v = Integer(path);
    if (v < lo || v > hi) Fail(path, allowed);
    return v;
  }
  // An array of numbers; `count` > 0 demands exactly that many.
  std::vector<double> Numbers(const std::string& path, std::size_t count = 0) const {
    std::vector<double> out;
    for (const toml::node& item : *merged_.at_path(path).as_array())
      out.push_back(AsNumber(item, path));
    if (count > 0 && out.size() != count) {
      Fail(path, fmt::format("an array of {} numbers", count));
    }
    return out;
  }
  Eigen::Vector3d Vector3(const std::string& path) const {
    const auto v = Numbers(path, 3);
    return {v[0], v[1], v[2]};
  }
  // A direction: only its sense matters, so a finite non-zero vector is scaled to a largest
  // component of 1 (1e300 or 1e-300 components then normalise without overflow).
  Eigen::Vector3d Direction(const std::string& path) const {
    const Eigen::Vector3d v = Vector3(path);
    const double largest = v.cwiseAbs().maxCoeff();
    return v.allFinite() && largest > 0.0 ? Eigen::Vector3d(v / largest) : v;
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
      if (items == nullptr || items->size() != count) {
        Fail(path, fmt::format("[] or a list of arrays of {} numbers each", count));
      }
      std::vector<double> values;
      for (const toml::node& item : *items) values.push_back(AsNumber(item, path));
      rows.push_back(values);
    }
    return rows;
  }

  std::vector<ResolvedKey> Resolved() const {
    std::vector<ResolvedKey> resolved;
    for (const std::string& key : LeafKeys(DefaultTable())) {
      resolved.push_back({key, Shown(key), origin_.at(key)});
    }
    return resolved;
  }

 private:
  bool IsSection(const std::string& path) const {
    const toml::node* node = DefaultTable().at_path(path).node();
    return node != nullptr && node->is_table();
  }

  toml::table merged_;
  std::map<std::string, std::string> origin_;  // every key's origin, whole
  std::map<std::string, std::string> where_;   // ... as messages show it
};

// A --set value that is not valid TOML is a string when it is a bare word (or empty); one
// that starts like a number, array, inline table or quoted string was meant as TOML.
bool IsBareWord(std::string_view value) {
  while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
  return value.empty() ||
         std::string_view("[{\"'+-.0123456789").find(value.front()) == std::string_view::npos;
}

// "key=value" → the value as TOML, or as a string when it is a bare word.
void ApplySet(Builder& builder, const std::string& setting) {
  const std::size_t eq = setting.find('=');
  const std::string origin = fmt::format("--set '{}'", setting);
  const std::string where = fmt::format("--set '{}'", Shorten(setting));
  std::string key = eq == std::string::npos ? setting : setting.substr(0, eq);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  while (!key.empty() && key.front() == ' ') key.erase(key.begin());
  if (eq == std::string::npos || key.empty()) {
    throw ConfigError(fmt::format("{}: expected key=value, e.g. --set sensor.beta_deg=60", where));
  }
  const std::string value = setting.substr(eq + 1);
  if (value.size() > kMaxConfigBytes) {
    throw ConfigError(fmt::format("{}: {}", where, TooBig("the value", value.size())));
  }
  const auto where_line = [&](int line) {
    return line > 1 ? fmt::format("{} (line {} of the value)", where, line) : where;
  };
  const std::string text = "v = " + value;  // the same lines as the value
  CheckText(text, where_line, Shorten(key));
  toml::table parsed;
  try {
    parsed = toml::parse(text);
  } catch (const toml::parse_error& error) {
    if (!IsBareWord(value)) {
      throw ConfigError(fmt::format("{}: not valid TOML: {}",
                                    where_line(static_cast<int>(error.source().begin.line)),
                                    Shorten(error.description(), 4 * kEchoBytes)));
    }
    parsed = toml::table{{"v", value}};  // a bare word: a string
  }
  if (parsed.size() != 1 || !parsed.contains("v")) parsed = toml::table{{"v", value}};
  builder.Set(key, *parsed.get("v"), origin, where);
}

// Runs `fn`; a ParameterError it throws becomes a ConfigError naming the key (`section`.field,
// unless `keys` maps the field elsewhere), its value as configured and where it came from.
template <typename Fn>
void WithOrigin(const Builder& builder, const std::string& section, Fn&& fn,
                const std::map<std::string, std::string>& keys = {}) {
  try {
    fn();
  } catch (const ParameterError& error) {
    const auto mapped = keys.find(error.field());
    const std::string key = mapped != keys.end() ? mapped->second : section + "." + error.field();
    throw ConfigError(fmt::format("{}: {} = {} is not allowed: {}", builder.Origin(key), key,
                                  builder.Has(key) ? builder.Echoed(key) : Shorten(error.value()),
                                  error.allowed()));
  }
}

void ReadScenario(const Builder& b, Config* config) {
  sim::Scenario& s = config->scenario;
  const double deg = DegToRad(1.0);
  s.sensor = config->sensor;
  s.estimator_name = config->estimator_name;

  s.sensor_mount.R_BS = b.Matrix3("sensor.r_bs");
  s.control.period_s = b.Number("control.period_s");
  s.control.bandwidth_rad_s = b.Number("control.bandwidth_rad_s");
  s.control.damping = b.Number("control.damping");
  s.control.rate_limit_rad_s = b.Number("control.rate_limit_deg_s") * deg;
  s.control.rate_deadband_rad_s = b.Number("control.rate_deadband_deg_s") * deg;
  s.control.hysteresis = b.Number("control.hysteresis");
  s.control.rate_damping_enter_rad_s = b.Number("control.rate_damping_enter_deg_s") * deg;
  s.control.rate_damping_exit_rad_s = b.Number("control.rate_damping_exit_deg_s") * deg;
  s.control.search_rate_rad_s = b.Number("control.search_rate_deg_s") * deg;
  s.control.search_axis_B = b.Direction("control.search_axis_b");
  s.control.hold_enter_rad = b.Number("control.hold_enter_deg") * deg;
  s.control.hold_exit_rad = b.Number("control.hold_exit_deg") * deg;
  s.control.e_target_B = b.Direction("control.e_target_b");
  WithOrigin(b, "control", [&] { control::ValidateControllerParams(s.control, s.sensor_mount); },
             {{"r_bs", "sensor.r_bs"}});
  s.control_enabled = b.Bool("control.enabled");
  s.guard_estimate = b.Bool("control.guard_estimate");
  s.consistency_tolerance = b.Number("control.consistency_tolerance");

  s.inertia_kg_m2 = b.Matrix3("spacecraft.inertia_kg_m2");
  WithOrigin(b, "spacecraft", [&] { dynamics::RigidBody check(s.inertia_kg_m2); });
  s.sun_N = b.Direction("spacecraft.sun_n");
  s.disturbance_B = b.Vector3("spacecraft.disturbance_n_m");

  const auto custom = b.Rows("thrusters.custom", 9);
  if (custom.empty()) {
    // The couples' four numbers, each checked against its own key and origin.
    const double inf = std::numeric_limits<double>::infinity();
    s.thrusters = dynamics::CouplesLayout(
        b.NumberIn(
            "thrusters.thrust_n", 0.0, dynamics::kMaxThrustN, true, false,
            fmt::format("a finite thrust in N, 0 < thrust_n <= {:.0f}", dynamics::kMaxThrustN)),
        b.NumberIn("thrusters.lever_arm_m", 0.0, dynamics::kMaxThrusterPositionM, true, false,
                   fmt::format("a finite arm in m, 0 < lever_arm_m <= {:.0f}",
                               dynamics::kMaxThrusterPositionM)),
        b.NumberIn("thrusters.min_on_time_s", 0.0, inf, false, true,
                   "a finite time >= 0 in s, at most control.period_s"),
        b.NumberIn("thrusters.isp_s", 0.0, inf, true, true, "a finite specific impulse > 0 in s"));
  } else {
    s.thrusters.clear();
    for (const auto& r : custom) {
      s.thrusters.push_back({{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, r[6], r[7], r[8]});
    }
    try {
      dynamics::ThrusterSet check(s.thrusters);
    } catch (const ParameterError& error) {
      b.Fail("thrusters.custom", error.value() + ": " + error.allowed());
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
  s.seed = static_cast<std::uint64_t>(
      b.IntegerIn("sim.seed", 0, kMaxSeed, fmt::format("an integer 0..{}", kMaxSeed)));
  s.success.angle_rad = b.Number("success.angle_deg") * deg;
  s.success.rate_rad_s = b.Number("success.rate_deg_s") * deg;
  s.success.window_s = b.Number("success.window_s");

  const Eigen::Vector3d rate = b.Vector3("initial.rate_deg_s");
  s.w_NB_B = rate * deg;
  const auto attitude = b.Numbers("initial.attitude");
  if (attitude.empty()) {
    const double alpha_deg = b.NumberIn("initial.sun_alpha_deg", 0.0, 180.0, false, false,
                                        "an angle in deg, 0 <= alpha <= 180");
    const double phi_deg =
        b.NumberIn("initial.sun_phi_deg", -std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::max(), false, false, "a finite angle in deg");
    s.q_NB = sim::AttitudeFromSunAngles(alpha_deg * deg, phi_deg * deg, s.sensor_mount.R_BS,
                                        s.sun_N.normalized());
  } else {
    Eigen::Vector4d q = Eigen::Vector4d::Zero();  // Eigen's coefficient order (x, y, z, w)
    if (attitude.size() == 4) q = {attitude[1], attitude[2], attitude[3], attitude[0]};
    const double largest = q.cwiseAbs().maxCoeff();
    if (attitude.size() != 4 || !q.allFinite() || !(largest > 0.0)) {
      b.Fail("initial.attitude", "[] or four finite numbers w, x, y, z, not all zero");
    }
    s.q_NB.coeffs() = (q / largest).normalized();
  }
  campaign::DispersionParams& d = config->dispersion;
  d.enabled = b.Bool("dispersion.enabled");
  d.rate_max_rad_s = b.Number("dispersion.rate_max_deg_s") * deg;
  d.sensor_scale_sigma = b.Number("dispersion.sensor_scale_sigma");
  d.sensor_bias_sigma = b.Number("dispersion.sensor_bias_sigma");
  d.sensor_noise_max = b.Number("dispersion.sensor_noise_max");
  // Checked here as 64-bit integers: a cast to int would wrap 2^32 + 10 to 10.
  d.adc_bits_min = static_cast<int>(
      b.IntegerIn("dispersion.adc_bits_min", 0, 24, "an integer 0..24 (0 and 0: no ADC)"));
  d.adc_bits_max = static_cast<int>(
      b.IntegerIn("dispersion.adc_bits_max", d.adc_bits_min, 24,
                  fmt::format("an integer adc_bits_min..24 ({}..24)", d.adc_bits_min)));
  d.dark_threshold = b.Number("dispersion.dark_threshold");
  d.sensor_misalignment_sigma_rad = b.Number("dispersion.sensor_misalignment_sigma_deg") * deg;
  d.gyro_bias_sigma_rad_s = b.Number("dispersion.gyro_bias_sigma_deg_h") * (deg / 3600.0);
  d.gyro_arw_max_rad_sqrt_s = b.Number("dispersion.gyro_arw_max_deg_sqrt_h") * (deg / 60.0);
  d.inertia_sigma = b.Number("dispersion.inertia_sigma");
  d.thrust_sigma = b.Number("dispersion.thrust_sigma");
  d.thruster_misalignment_sigma_rad = b.Number("dispersion.thruster_misalignment_sigma_deg") * deg;
  WithOrigin(b, "dispersion", [&] { campaign::ValidateDispersion(d); });
  config->cases =
      b.IntegerIn("campaign.cases", 1, kMaxCases, fmt::format("an integer 1..{}", kMaxCases));
  config->campaign_seed = static_cast<std::uint64_t>(
      b.IntegerIn("campaign.seed", 0, kMaxSeed, fmt::format("an integer 0..{}", kMaxSeed)));

  WithOrigin(b, "sim", [&] { sim::ValidateScenario(s); },
             {{"angle_deg", "success.angle_deg"},
              {"rate_deg_s", "success.rate_deg_s"},
              {"window_s", "success.window_s"},
              {"period_s", "control.period_s"},
              {"sample_period_s", "gyro.sample_period_s"},
              {"disturbance_n_m", "spacecraft.disturbance_n_m"},
              {"sun_n", "spacecraft.sun_n"},
              {"initial_rate_deg_s", "initial.rate_deg_s"},
              {"consistency_tolerance", "control.consistency_tolerance"},
              {"min_on_time_s", "thrusters.min_on_time_s"},
              {"estimator", "estimator.name"}});
}

// The configuration from a document's text (none: the default alone), then `sets`.
Config Build(const std::optional<std::string_view>& text, std::string_view source,
             const std::vector<std::string>& sets) {
  Builder builder;
  if (text) {
    const std::string name = Shorten(source, 4 * kEchoBytes);
    if (text->size() > kMaxConfigBytes) {
      throw ConfigError(fmt::format("{}: {}", name, TooBig("the document", text->size())));
    }
    CheckText(*text, [&](int line) { return fmt::format("{}:{}", name, line); });
    toml::table table;
    try {
      table = toml::parse(*text, name);
    } catch (const toml::parse_error& error) {
      throw ConfigError(fmt::format("{}:{}: not valid TOML: {}", name, error.source().begin.line,
                                    Shorten(error.description(), 4 * kEchoBytes)));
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
    builder.Fail("estimator.name", error.allowed());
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

// What the file type `mode` is called in messages.

// The text of the --config file `path`: a regular file (never a device such as /dev/zero, a
// FIFO or a socket, which need not end) of at most kMaxConfigBytes.
std::string ReadConfigFile(const std::string& path) {
  try {
    return ReadRegularFile(path, kMaxConfigBytes);
  } catch (const FileError& error) {
    const std::string shown = Shorten(path, 4 * kEchoBytes);
    if (error.too_big_bytes() > 0) {
      throw ConfigError(
          fmt::format("--config {}: {}", shown, TooBig("the file", error.too_big_bytes())));
    }
    throw ConfigError(fmt::format("--config {}: cannot read the file: {}; a regular TOML file is "
                                  "needed",
                                  shown, error.reason()));
  }
}

}  // namespace

std::string_view DefaultConfigToml() { return kDefaultToml; }

ConfigError::ConfigError(const std::string& message) : std::runtime_error(OneLine(message)) {}

Config LoadConfig(const std::optional<std::string>& path, const std::vector<std::string>& sets) {
  if (!path) return Build(std::nullopt, "", sets);
  return Build(ReadConfigFile(*path), *path, sets);
}

Config ParseConfig(const std::optional<std::string_view>& text, std::string_view source,
                   const std::vector<std::string>& sets) {
  return Build(text, source, sets);
}

}  // namespace heliotrope::io

// Every key of the default configuration, table-driven: values it must refuse (out of range
// on each side, wrong type, NaN and infinities, arrays of the wrong length or with a bad
// item) and one it must take. The keys are enumerated from DefaultConfigToml(), so a key
// added without a row here fails the test.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "heliotrope/io/config.h"
#include "heliotrope/io/format.h"
#include "heliotrope/sim/parameters.h"
#include "heliotrope/testing/scratch.h"

namespace heliotrope::io {
namespace {

namespace fs = std::filesystem;

struct KeyRow {
  std::string key;
  std::vector<std::string> out_of_range;  ///< TOML literals the key must refuse
  std::string good;                       ///< a TOML literal the key must take
  std::size_t items = 0;                  ///< for an array whose default is empty: its length
};

// The twelve default thrusters (six couples) written as thrusters.custom.
std::string CouplesAsCustom() {
  std::string rows = "[";
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int s : {+1, -1}) {
      for (int side : {+1, -1}) {
        double r[3] = {0, 0, 0}, d[3] = {0, 0, 0};
        r[b] = side;
        d[c] = side * s;
        rows += rows.size() > 1 ? ", [" : "[";
        for (double v : {r[0], r[1], r[2], d[0], d[1], d[2]}) {
          rows += std::to_string(static_cast<int>(v));
          rows += ", ";
        }
        rows += "5, 0.02, 220]";
      }
    }
  }
  return rows + "]";
}

const std::vector<KeyRow>& Rows() {
  static const std::vector<KeyRow> rows = {
      // (fields in name order, as messages echo a table)
      {"faults",
       {"[{component = \"pump\", index = 1, kind = \"dead\", start_s = 0}]",
        "[{component = \"cell\", kind = \"dead\", start_s = 0}]",
        "[{component = \"cell\", index = 5, kind = \"dead\", start_s = 0}]",
        "[{component = \"cell\", index = 1, kind = \"stuck_on\", start_s = 0}]",
        "[{component = \"cell\", index = 1, kind = \"dead\", start_s = 0, value = 0.5}]",
        "[{component = \"cell\", index = 1, kind = \"stuck\", start_s = 0}]",
        "[{component = \"cell\", index = 1, kind = \"stuck\", start_s = 0, value = 1.5}]",
        "[{component = \"cell\", index = 1, kind = \"dead\", start_s = -1}]",
        "[{component = \"cell\", index = 1, kind = \"dead\", start_s = nan}]",
        "[{component = \"cell\", duration_s = 0, index = 1, kind = \"dead\", start_s = 1}]",
        "[{component = \"cell\", index = 1, kind = \"dead\", size = 2, start_s = 0}]",
        "[{component = \"cell\", index = 1.5, kind = \"dead\", start_s = 0}]",
        "[{component = 3, index = 1, kind = \"dead\", start_s = 0}]",
        "[{component = \"thruster\", index = 13, kind = \"stuck_on\", start_s = 0}]",
        "[{component = \"gyro\", index = 4, kind = \"stuck\", start_s = 0}]",
        "[{component = \"gyro\", index = 1, kind = \"bias_step\", start_s = 0, value = 400}]",
        "[{component = \"gyro\", index = 1, kind = \"noisy\", start_s = 0, value = -1}]"},
       "[{component = \"cell\", index = 2, kind = \"stuck\", value = 0.5, start_s = 150.0}]"},
      {"sensor.beta_deg", {"0", "90", "-1", "95"}, "60"},
      {"sensor.alpha_m_deg", {"0", "90", "-5"}, "65"},
      {"sensor.eps_pr_deg", {"0", "90.5", "-1"}, "90"},
      {"sensor.i_max", {"0", "-1"}, "2.5"},
      {"sensor.r_bs",
       {"[1, 0, 0, 0, 1, 0, 0, 0, 2]", "[1, 0, 0, 0, 1, 0, 0, 0, -1]",
        "[0, 0, 0, 0, 0, 0, 0, 0, 0]"},
       "[0, 0, 1, 0, -1, 0, 1, 0, 0]"},
      {"estimator.name", {"\"kalman\"", "\"Paper\"", "\"\""}, "\"paper\""},
      {"estimator.coast_max_s", {"0", "-5", "100000000"}, "120"},
      {"initial.sun_alpha_deg", {"-1", "180.5"}, "150"},
      {"initial.sun_phi_deg", {}, "-90"},
      {"initial.rate_deg_s", {"[361, 0, 0]", "[0, 0, -400]"}, "[1, -1, 0.5]"},
      {"initial.attitude", {"[0, 0, 0, 0]"}, "[1, 0, 0, 0]", 4},
      {"spacecraft.inertia_kg_m2",
       {"[700, 1, 0, 0, 650, 0, 0, 0, 550]", "[-700, 0, 0, 0, 650, 0, 0, 0, 550]",
        "[0, 0, 0, 0, 0, 0, 0, 0, 0]"},
       "[100, 0, 0, 0, 100, 0, 0, 0, 100]"},
      {"spacecraft.sun_n", {"[0, 0, 0]"}, "[0, 1, 0]"},
      {"spacecraft.disturbance_n_m", {}, "[0.001, 0, 0]"},
      {"thrusters.thrust_n", {"0", "-5", "1000001"}, "10"},
      {"thrusters.lever_arm_m", {"0", "-1", "1001"}, "0.5"},
      {"thrusters.min_on_time_s", {"-0.01", "0.5"}, "0"},
      {"thrusters.isp_s", {"0", "-220"}, "300"},
      {"thrusters.custom",
       {"1", "[1]", "[[0, 1, 0]]", "[[0, 1, 0, 0, 0, 1, 5, 0.02, \"a\"]]",
        "[[0, 1, 0, 0, 0, 1, 5, 0.02, nan]]", "[[0, 1, 0, 0, 0, 1, inf, 0.02, 220]]",
        "[[0, 1, 0, 0, 0, 1, 5, 0.02, 220]]", "[[2000, 1, 0, 0, 0, 1, 5, 0.02, 220]]",
        "[[0, 1, 0, 0, 0, 1, 2000000, 0.02, 220]]", "[[0, 1, 0, 0, 0, 0, 5, 0.02, 220]]"},
       CouplesAsCustom()},
      {"gyro.bias_deg_h", {}, "[1, 2, 3]"},
      {"gyro.arw_deg_sqrt_h", {"-0.1"}, "0.01"},
      {"gyro.quantisation_deg_s", {"-0.001"}, "0.001"},
      {"gyro.sample_period_s", {"0", "-0.1", "10000001"}, "0.05"},
      {"control.enabled", {}, "false"},
      {"control.period_s", {"0", "-0.1", "10000001"}, "0.2"},
      {"control.bandwidth_rad_s", {"0", "-0.1"}, "0.2"},
      {"control.damping", {"0", "-1"}, "0.7"},
      {"control.rate_limit_deg_s", {"0", "-1"}, "2"},
      {"control.rate_deadband_deg_s", {"0", "-0.01"}, "0.02"},
      {"control.hysteresis", {"-0.1", "1"}, "0"},
      {"control.rate_damping_enter_deg_s", {"0", "-1"}, "2"},
      {"control.rate_damping_exit_deg_s", {"0", "-1", "1.5"}, "0.5"},
      {"control.search_rate_deg_s", {"0", "-0.5"}, "1"},
      {"control.search_axis_b", {"[0, 0, 1]", "[0, 0, 0]"}, "[0, 1, 0]"},
      {"control.search_max_turns", {"0", "-1", "1001"}, "2.5"},
      {"control.search_retry_s", {"0", "-1", "100000000"}, "600"},
      {"control.sun_confirm_s", {"-1", "100000000"}, "0.5"},
      {"control.hold_enter_deg", {"0", "-1"}, "2"},
      {"control.hold_exit_deg", {"0", "-1", "0.5", "181"}, "5"},
      {"control.e_target_b", {"[0, 0, 0]"}, "[0, 0, 1]"},
      {"control.guard_estimate", {}, "false"},
      {"control.consistency_tolerance", {"0", "-0.001"}, "0.01"},
      {"sim.step_s", {"0", "-0.1", "0.03", "0.2"}, "0.05"},
      {"sim.time_limit_s", {"0", "-1", "10000001"}, "600"},
      {"sim.stop_at_success", {}, "false"},
      {"sim.phi_err_min_alpha_deg", {"-1", "181"}, "0"},
      {"sim.seed", {"-1"}, "42"},
      {"dispersion.enabled", {}, "false"},
      {"dispersion.rate_max_deg_s", {"-1", "361"}, "2"},
      {"dispersion.sensor_scale_sigma", {"-0.01", "0.3"}, "0.1"},
      {"dispersion.sensor_bias_sigma", {"-0.01", "1.5"}, "0.01"},
      {"dispersion.sensor_noise_max", {"-0.01", "1.5"}, "0"},
      {"dispersion.adc_bits_min", {"-1", "25", "4294967306"}, "8"},
      {"dispersion.adc_bits_max", {"-1", "25", "9"}, "12"},
      {"dispersion.dark_threshold", {"-0.01", "1"}, "0"},
      {"dispersion.sensor_misalignment_sigma_deg", {"-0.1", "181"}, "1"},
      {"dispersion.gyro_bias_sigma_deg_h", {"-1"}, "0"},
      {"dispersion.gyro_arw_max_deg_sqrt_h", {"-0.05"}, "0.1"},
      {"dispersion.inertia_sigma", {"-0.05", "0.3"}, "0.1"},
      {"dispersion.thrust_sigma", {"-0.03"}, "0.1"},
      {"dispersion.thruster_misalignment_sigma_deg", {"-0.5", "30.5"}, "20"},
      {"dispersion.orbit_phase", {}, "false"},
      {"dispersion.epoch_window_days", {"-1", "3654"}, "30"},
      {"dispersion.fault_probability", {"-0.1", "1.1"}, "0.5"},
      {"dispersion.fault_kinds",
       {"1", "[1]", "[]", "[\"cell:pump\"]", "[\"thruster:dead\"]", "[\"cell:dead\", \"cell:dead\"]"},
       "[\"cell:dead\", \"gyro:stuck\"]"},
      {"dispersion.fault_start_min_s", {"-1", "10000001"}, "10"},
      {"dispersion.fault_start_max_s", {"-1", "10000001"}, "400"},
      {"campaign.cases", {"0", "-1", "100000001"}, "3"},
      {"campaign.seed", {"-1"}, "7"},
      {"success.angle_deg", {"0", "-2", "181"}, "5"},
      {"success.rate_deg_s", {"0", "-0.05"}, "0.1"},
      {"success.window_s", {"-1", "10000001"}, "0"},
      {"orbit.central_body", {"\"mars\"", "\"Moon\"", "\"\""}, "\"moon\""},
      {"orbit.epoch_utc",
       {"\"2023-08-21\"", "\"1850-01-01T00:00:00Z\""},
       "\"2024-01-01T00:00:00Z\""},
      {"orbit.epoch_offset_s", {"-3155760001", "3155760001"}, "86400"},
      {"orbit.semi_major_axis_km", {"0", "-1"}, "1900"},
      {"orbit.eccentricity", {"-0.1", "1"}, "0.02"},
      {"orbit.inclination_deg", {"-1", "181"}, "45"},
      {"orbit.raan_deg", {}, "30"},
      {"orbit.arg_periapsis_deg", {}, "10"},
      {"orbit.true_anomaly_deg", {}, "-90"},
      {"orbit.onboard_sun_distance", {}, "false"},
      {"albedo.enabled", {"1"}, "false"},
      {"albedo.moon", {"-0.01", "1.01"}, "0.2"},
      {"albedo.earth", {"-0.01", "1.01"}, "0.35"},
      {"albedo.update_deg", {"-0.01", "1.01"}, "0.5"},
      {"albedo.fsw_dark_threshold", {"-0.01", "1.01"}, "0.08"},
      {"fdir.enabled", {"1"}, "false"},
      {"fdir.cell_confirm", {"0", "1000001"}, "3"},
      {"fdir.cell_track_age_s", {"0", "10000001"}, "5"},
      {"fdir.cell_miss", {"-0.1", "1.1"}, "0.2"},
      {"fdir.cell_track_deg", {"0", "181"}, "3"},
      {"fdir.thruster_window_s", {"0", "10000001"}, "0.5"},
      {"fdir.thruster_threshold_n_m", {"0", "-1"}, "2"},
      {"fdir.thruster_relative", {"-0.1"}, "0.3"},
      {"fdir.thruster_confirm_s", {"-1", "10000001"}, "1"},
      {"fdir.valves_closable", {"0"}, "false"},
      {"fdir.valve_test_s", {"0", "10000001"}, "3"},
      {"fdir.gyro_window_s", {"0", "10000001"}, "3"},
      {"fdir.fix_scale_free_deg", {"0", "181"}, "3"},
      {"fdir.gyro_fix_min_current", {"-0.1", "1.1"}, "0.1"},
      {"fdir.gyro_threshold_deg_s", {"0", "361"}, "0.3"},
      {"fdir.gyro_confirm_s", {"0", "10000001"}, "1"},
      {"fdir.sun_rate_window_s", {"0", "10000001"}, "1"},
  };
  return rows;
}

const toml::table& Defaults() {
  static const toml::table table = toml::parse(DefaultConfigToml());
  return table;
}

std::vector<std::string> DefaultKeys(const toml::table& table, const std::string& prefix = "") {
  std::vector<std::string> keys;
  for (const auto& [name, node] : table) {
    const std::string key = prefix + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      const auto more = DefaultKeys(*sub, key + ".");
      keys.insert(keys.end(), more.begin(), more.end());
    } else {
      keys.push_back(key);
    }
  }
  return keys;
}

// `n` items, the first `first`, the others 0: "[first, 0, 0]".
std::string Array(std::size_t n, const std::string& first) {
  std::string out = "[";
  for (std::size_t k = 0; k < n; ++k) out += (k == 0 ? first : ", 0");
  return out + "]";
}

// The values every key of this type must refuse, besides its row's.
std::vector<std::string> TypeErrors(const toml::node& def, const KeyRow& row) {
  // Beyond a double or a 64-bit integer: out of range, not "a string".
  if (def.is_floating_point()) {
    return {
        "nan", "inf", "-inf", "\"text\"", "true", "[1]", "1e400", "-1e400", "99999999999999999999"};
  }
  if (def.is_integer()) {
    return {"1.5",
            "nan",
            "inf",
            "-inf",
            "\"text\"",
            "true",
            "[1]",
            "99999999999999999999",
            "-9223372036854775809",
            "1e400"};
  }
  if (def.is_boolean()) return {"1", "\"true\"", "[]"};
  if (def.is_string()) return {"3", "true", "[\"paper\"]"};
  const toml::array& array = *def.as_array();
  if (!array.empty() && !array.get(0)->is_floating_point()) return {};
  const std::size_t n = array.empty() ? row.items : array.size();
  if (n == 0) return {"1", "\"text\"", "true"};  // thrusters.custom: its row lists the rest
  std::vector<std::string> bad = {"1",
                                  "\"text\"",
                                  Array(n - 1, "1"),
                                  Array(n + 1, "1"),
                                  Array(n, "\"a\""),
                                  Array(n, "nan"),
                                  Array(n, "inf"),
                                  Array(n, "-inf"),
                                  Array(n, "true")};
  std::string nested = "[[1]";  // an array where a number is due
  for (std::size_t k = 1; k < n; ++k) nested += ", 0";
  bad.push_back(nested + "]");
  return bad;
}

// Spaces and quotes dropped: the message may write [1, 0] for [1,0] and 'a' for "a".
std::string Squeeze(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c != ' ' && c != '\'' && c != '"') out += c;
  }
  return out;
}

// The message of the ConfigError, or a description of what else happened.
std::string ErrorOf(const std::optional<std::string>& path, const std::vector<std::string>& sets,
                    bool* threw) {
  *threw = false;
  try {
    LoadConfig(path, sets);
  } catch (const ConfigError& error) {
    *threw = true;
    return error.what();
  } catch (const std::exception& error) {
    return std::string("not a ConfigError: ") + error.what();
  }
  return "it loaded";
}

// A refusal names, after its origin, the key and the value, and says what is allowed.
void ExpectRefusal(const std::string& message, bool threw, const std::string& origin,
                   const std::string& key, const std::string& value) {
  SCOPED_TRACE(key + " = " + value + " (" + origin + ")");
  ASSERT_TRUE(threw) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  ASSERT_EQ(message.rfind(origin + ": ", 0), 0u) << message;
  const std::string body = message.substr(origin.size() + 2);
  EXPECT_NE(body.find(key), std::string::npos) << message;
  EXPECT_NE(Squeeze(body).find(Squeeze(value)), std::string::npos) << message;
  const std::size_t allowed = body.find(" is not allowed: ");
  const std::size_t must = body.find(" must be ");
  EXPECT_TRUE((allowed != std::string::npos && body.size() > allowed + 17) ||
              (must != std::string::npos && body.size() > must + 9))
      << message;
}

fs::path TempFile(const std::string& name) {
  static const heliotrope::testing::ScratchFolder dir("config_keys_test");
  return dir.path() / name;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path path = TempFile(name);
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

TEST(ConfigKeysTest, EveryKeyHasARowAndEveryRowAKey) {
  std::set<std::string> rows;
  for (const KeyRow& row : Rows()) {
    EXPECT_TRUE(rows.insert(row.key).second) << "two rows for " << row.key;
    EXPECT_NE(Defaults().at_path(row.key).node(), nullptr) << "no key " << row.key;
  }
  const auto keys = DefaultKeys(Defaults());
  EXPECT_GT(keys.size(), 60u);
  for (const std::string& key : keys) {
    EXPECT_TRUE(rows.count(key)) << "the key " << key
                                 << " has no row in config_keys_test.cc: add its bad values and "
                                    "a good one";
  }
  // The resolved list is the same set of keys.
  std::vector<std::string> resolved;
  for (const ResolvedKey& key : LoadConfig(std::nullopt, {}).resolved) resolved.push_back(key.key);
  std::vector<std::string> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  std::sort(resolved.begin(), resolved.end());
  EXPECT_EQ(resolved, sorted);
}

TEST(ConfigKeysTest, EveryKeyRefusesItsBadValuesByNameValueAndRange) {
  int checked = 0;
  for (const KeyRow& row : Rows()) {
    const toml::node* def = Defaults().at_path(row.key).node();
    ASSERT_NE(def, nullptr) << row.key;
    std::vector<std::string> bad = TypeErrors(*def, row);
    bad.insert(bad.end(), row.out_of_range.begin(), row.out_of_range.end());
    const std::size_t dot = row.key.rfind('.');
    const std::string table = row.key.substr(0, dot), leaf = row.key.substr(dot + 1);
    for (const std::string& value : bad) {
      bool threw = false;
      const std::string setting = row.key + "=" + value;
      const std::string set_error = ErrorOf(std::nullopt, {setting}, &threw);
      // (a long setting is named cut short, as every message names it)
      ExpectRefusal(set_error, threw, "--set '" + Shorten(setting) + "'", row.key, value);
      // The same value from a file names the file and the line.
      const std::string file =
          Write("bad.toml", dot == std::string::npos  // a top-level key, before every table
                                ? "# a comment\n\n" + leaf + " = " + value + "\n"
                                : "# a comment\n[" + table + "]\n" + leaf + " = " + value + "\n");
      const std::string file_error = ErrorOf(file, {}, &threw);
      ExpectRefusal(file_error, threw, file + ":3", row.key, value);
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);
}

// Values just beyond each bound declared in the parameter table (sim::Parameters()), or at
// it where the bound is open: each is refused naming the key, the value and the declared range.
std::vector<std::string> BeyondTheBounds(const sim::Parameter& p) {
  const auto beyond = [](double bound, double sign, bool open) {
    return fmt::format("{}", open ? bound : bound + sign * 1e-6 * std::max(1.0, std::abs(bound)));
  };
  std::vector<std::string> bad;
  const sim::Range& r = p.range;
  if (p.kind == sim::Kind::kNumber || p.kind == sim::Kind::kVector3) {
    if (std::isfinite(r.min)) bad.push_back(beyond(r.min, -1.0, r.min_open));
    if (std::isfinite(r.max)) bad.push_back(beyond(r.max, +1.0, r.max_open));
    if (p.kind == sim::Kind::kVector3) {
      for (std::string& value : bad) value = "[" + value + ", 0, 0]";
    }
  } else if (p.kind == sim::Kind::kInt || p.kind == sim::Kind::kLong ||
             p.kind == sim::Kind::kUint64) {
    bad.push_back(std::to_string(r.int_min - 1));
    if (r.int_max < std::numeric_limits<std::int64_t>::max()) {
      bad.push_back(std::to_string(r.int_max + 1));
    }
  }
  return bad;
}

TEST(ConfigKeysTest, EveryDeclaredBoundIsEnforcedAtItsEdge) {
  int checked = 0;
  for (const sim::Parameter& p : sim::Parameters()) {
    const std::string key(p.key);
    for (const std::string& value : BeyondTheBounds(p)) {
      bool threw = false;
      const std::string setting = key + "=" + value;
      const std::string error = ErrorOf(std::nullopt, {setting}, &threw);
      ExpectRefusal(error, threw, "--set '" + setting + "'", key, value);
      EXPECT_NE(error.find(sim::AllowedInFile(p)), std::string::npos)
          << error << " does not say " << sim::AllowedInFile(p);
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(ConfigKeysTest, EveryKeyTakesItsGoodValue) {
  for (const KeyRow& row : Rows()) {
    const std::string setting = row.key + "=" + row.good;
    bool threw = false;
    const std::string error = ErrorOf(std::nullopt, {setting}, &threw);
    EXPECT_EQ(error, "it loaded") << setting;
    if (threw) continue;
    bool found = false;
    for (const ResolvedKey& key : LoadConfig(std::nullopt, {setting}).resolved) {
      if (key.key != row.key) continue;
      found = true;
      EXPECT_EQ(key.origin, "--set '" + setting + "'");
    }
    EXPECT_TRUE(found) << row.key;
  }
}

TEST(ConfigKeysTest, NumbersAcceptIntegersAndIntegersRefuseFractions) {
  const Config config = LoadConfig(std::nullopt, {"sensor.i_max=2", "campaign.cases=5"});
  EXPECT_EQ(config.sensor.i_max, 2.0);
  EXPECT_EQ(config.cases, 5);
  bool threw = false;
  const std::string error = ErrorOf(std::nullopt, {"campaign.cases=5.0"}, &threw);
  EXPECT_NE(error.find("campaign.cases' must be an integer, got a number (5)"), std::string::npos)
      << error;
}

TEST(ConfigKeysTest, CrossKeyLimitsNameBothKeys) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"control.rate_damping_enter_deg_s=0.5",
       {"control.rate_damping_exit_deg_s = 0.8", "rate_damping_enter_deg_s = 0.5"}},
      {"control.hold_enter_deg=3.5", {"control.hold_exit_deg = 3", "hold_enter_deg = 3.5"}},
      {"control.period_s=0.05", {"sim.step_s = 0.1", "control.period_s = 0.05"}},
      {"dispersion.adc_bits_min=16", {"dispersion.adc_bits_max = 14", "16..24"}},
  };
  for (const auto& [setting, parts] : cases) {
    bool threw = false;
    const std::string error = ErrorOf(std::nullopt, {setting}, &threw);
    EXPECT_TRUE(threw) << setting;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    for (const std::string& part : parts) {
      EXPECT_NE(error.find(part), std::string::npos) << setting << ": " << error;
    }
  }
}

TEST(ConfigKeysTest, UnknownKeysInFileAndSetNameTheKeyAndWhatIsKnown) {
  struct Case {
    std::string file_text;  // "" for a --set
    std::string setting;
    std::string origin;
    std::vector<std::string> parts;
  };
  const std::string top = Write("top.toml", "colour = \"red\"\n");
  const std::string inner = Write("inner.toml", "[sensor]\nbeta_deg = 60\ncolour = 1\n");
  const std::string table = Write("table.toml", "\n[sensors]\nbeta_deg = 60\n");
  const std::string section_value = Write("section.toml", "sensor = 1\n");
  const std::vector<Case> cases = {
      {top, "", top + ":1", {"unknown key 'colour'", "the tables are", "sensor"}},
      {inner,
       "",
       inner + ":3",
       {"unknown key 'sensor.colour'", "the keys of [sensor]", "beta_deg"}},
      {table, "", table + ":2", {"unknown key 'sensors'", "the tables are", "sensor"}},
      {section_value, "", section_value + ":1", {"'sensor'", "is a table", "sensor.beta_deg"}},
      {"", "colour=red", "--set 'colour=red'", {"unknown key 'colour'", "red", "the tables are"}},
      {"",
       "sensor.colour=1",
       "--set 'sensor.colour=1'",
       {"unknown key 'sensor.colour'", "(= 1)", "the keys of [sensor]", "i_max"}},
      {"", "sensor=1", "--set 'sensor=1'", {"is a table", "sensor.beta_deg"}},
      {"", "sensor.beta_deg.x=1", "--set 'sensor.beta_deg.x=1'", {"unknown key"}},
  };
  for (const Case& c : cases) {
    bool threw = false;
    const std::string error = c.file_text.empty() ? ErrorOf(std::nullopt, {c.setting}, &threw)
                                                  : ErrorOf(c.file_text, {}, &threw);
    SCOPED_TRACE(c.origin);
    EXPECT_TRUE(threw) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(error.rfind(c.origin + ": ", 0), 0u) << error;
    for (const std::string& part : c.parts) {
      EXPECT_NE(error.find(part), std::string::npos) << "'" << part << "' not in: " << error;
    }
  }
}

TEST(ConfigKeysTest, MissingFolderMalformedAndNonUtf8FilesAreOneLineNamingThePath) {
  const std::string folder = TempFile("a_folder.toml").string();
  fs::create_directories(folder);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {TempFile("missing.toml").string(), "cannot read the file"},
      {folder, "it is a folder"},
      {Write("syntax.toml", "[sensor]\nbeta_deg = = 3\n"), ":2: not valid TOML"},
      {Write("utf8.toml", "[sensor]\n# \xff\xfe\nbeta_deg = 60\n"), ":2: not valid TOML"},
      {Write("twice.toml", "[sensor]\nbeta_deg = 60\nbeta_deg = 61\n"), ":3: not valid TOML"},
  };
  for (const auto& [path, part] : cases) {
    bool threw = false;
    const std::string error = ErrorOf(path, {}, &threw);
    EXPECT_TRUE(threw) << path << ": " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find(part), std::string::npos) << error;
  }
  // An empty file is a valid TOML document: the defaults.
  EXPECT_NO_THROW(LoadConfig(Write("empty.toml", ""), {}));
}

TEST(ConfigKeysTest, AStringWithANewlineStaysOnOneLine) {
  bool threw = false;
  const std::string error = ErrorOf(std::nullopt, {"estimator.name=\"a\\nb\""}, &threw);
  EXPECT_TRUE(threw);
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  const std::string file = Write("newline.toml", "[estimator]\nname = \"\"\"\nx\ny\"\"\"\n");
  const std::string file_error = ErrorOf(file, {}, &threw);
  EXPECT_TRUE(threw);
  EXPECT_EQ(file_error.find('\n'), std::string::npos) << file_error;
}

TEST(ConfigKeysTest, DirectionsOfAnyFiniteLengthAreNormalised) {
  const Config config = LoadConfig(
      std::nullopt, {"initial.attitude=[1e300, 1e300, 0, 0]", "spacecraft.sun_n=[1e-300, 0, 0]",
                     "control.e_target_b=[0, 0, -1e300]"});
  EXPECT_NEAR(config.scenario.q_NB.w(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(config.scenario.q_NB.x(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(config.scenario.sun_N, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(config.scenario.control.e_target_B, Eigen::Vector3d(0, 0, -1));
}

}  // namespace
}  // namespace heliotrope::io

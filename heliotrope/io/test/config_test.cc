#include "heliotrope/io/config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "heliotrope/math/angles.h"

namespace heliotrope::io {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("heliotrope_config_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

// The message of the ConfigError that loading throws, or "" if it loads.
std::string ErrorOf(const std::optional<std::string>& path, const std::vector<std::string>& sets) {
  try {
    LoadConfig(path, sets);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

void ExpectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(ConfigTest, DefaultIsTheSpecsSensorExactly) {
  const Config config = LoadConfig(std::nullopt, {});
  const auto expected = sensor::DefaultPyramidSensorParams();
  EXPECT_EQ(config.sensor.beta, expected.beta);  // the TOML decimal round-trips arctan √6
  EXPECT_EQ(config.sensor.alpha_m, expected.alpha_m);
  EXPECT_EQ(config.sensor.eps_pr, expected.eps_pr);
  EXPECT_EQ(config.sensor.i_max, expected.i_max);
  EXPECT_EQ(config.estimator_name, "tracking");  // the best we measured; "paper" is one key away
  EXPECT_TRUE(config.warnings.empty());
}

TEST(ConfigTest, DefaultTextDocumentsEveryKeyWithItsUnit) {
  const std::string text(DefaultConfigToml());
  for (const char* part : {"beta_deg", "alpha_m_deg", "eps_pr_deg", "i_max", "[deg]", "name"}) {
    ExpectContains(text, part);
  }
}

TEST(ConfigTest, SetOverridesTheFileAndAcceptsTomlValuesAndBareWords) {
  const std::string file = WriteTemp("set.toml", "[sensor]\nbeta_deg = 50.0\nalpha_m_deg = 65\n");
  const Config config =
      LoadConfig(file, {"sensor.beta_deg=55", "estimator.name=paper", "sensor.i_max = 2.5"});
  EXPECT_DOUBLE_EQ(config.sensor.beta, DegToRad(55.0));
  EXPECT_DOUBLE_EQ(config.sensor.alpha_m, DegToRad(65.0));  // integer accepted as a number
  EXPECT_EQ(config.sensor.i_max, 2.5);
  EXPECT_EQ(LoadConfig(std::nullopt, {"estimator.name=\"paper\""}).estimator_name, "paper");
  bool found = false;
  for (const ResolvedKey& key : config.resolved) {
    if (key.key == "sensor.alpha_m_deg") {
      found = true;
      EXPECT_EQ(key.origin, file + ":3");
    }
  }
  EXPECT_TRUE(found);
}

TEST(ConfigTest, UnknownKeyNamesFileLineAndKey) {
  const std::string file = WriteTemp("unknown.toml", "[sensor]\nbeta_deg = 60.0\nbeta = 1.0\n");
  const std::string error = ErrorOf(file, {});
  ExpectContains(error, file + ":3");
  ExpectContains(error, "unknown key 'sensor.beta'");
  ExpectContains(ErrorOf(std::nullopt, {"sensor.gamma_deg=3"}), "--set 'sensor.gamma_deg=3'");
  ExpectContains(ErrorOf(WriteTemp("section.toml", "[sensors]\nbeta_deg = 60\n"), {}),
                 "unknown key 'sensors'");
}

TEST(ConfigTest, WrongTypeNamesFileLineAndKey) {
  const std::string file = WriteTemp("type.toml", "\n[sensor]\n\neps_pr_deg = \"eighty\"\n");
  const std::string error = ErrorOf(file, {});
  ExpectContains(error, file + ":4");
  ExpectContains(error, "'sensor.eps_pr_deg' must be a number");
  const std::string set_error = ErrorOf(std::nullopt, {"sensor.beta_deg=steep"});
  ExpectContains(set_error, "--set 'sensor.beta_deg=steep'");
  ExpectContains(set_error, "must be a number, got a string");
  ExpectContains(ErrorOf(std::nullopt, {"estimator.name=3"}), "must be a string");
  ExpectContains(ErrorOf(std::nullopt, {"sensor.beta_deg=[1, 2]"}), "got an array");
}

TEST(ConfigTest, OutOfRangeNamesOriginKeyValueAndRange) {
  const std::string file = WriteTemp("range.toml", "[sensor]\nbeta_deg = 95.0\n");
  const std::string error = ErrorOf(file, {});
  ExpectContains(error, file + ":2");
  ExpectContains(error, "sensor.beta_deg = 95");
  ExpectContains(error, "0 < beta_deg < 90");
  ExpectContains(ErrorOf(std::nullopt, {"sensor.i_max=-1"}), "sensor.i_max = -1");
  ExpectContains(ErrorOf(std::nullopt, {"sensor.eps_pr_deg=nan"}), "sensor.eps_pr_deg = nan");
  ExpectContains(ErrorOf(std::nullopt, {"sensor.alpha_m_deg=inf"}), "sensor.alpha_m_deg = inf");
  ExpectContains(ErrorOf(std::nullopt, {"estimator.name=kalman"}), "one of: paper");
}

TEST(ConfigTest, MalformedInputIsReported) {
  const std::string file = WriteTemp("broken.toml", "[sensor]\nbeta_deg = = 3\n");
  ExpectContains(ErrorOf(file, {}), file + ":2");
  ExpectContains(ErrorOf("/nonexistent/heliotrope.toml", {}), "cannot read");
  ExpectContains(ErrorOf(std::nullopt, {"sensor.beta_deg"}), "expected key=value");
}

TEST(ConfigTest, ScenarioKeysReachTheScenario) {
  const Config def = LoadConfig(std::nullopt, {});
  EXPECT_EQ(def.scenario.thrusters.size(), 12u);
  EXPECT_EQ(def.scenario.inertia_kg_m2(1, 1), 650.0);
  EXPECT_NEAR(def.scenario.w_NB_B.y(), DegToRad(-0.03), 1e-18);
  // The default couples written out as a custom list give the same thrusters.
  std::string rows = "thrusters.custom=[";
  for (const auto& t : def.scenario.thrusters) {
    rows += '[';
    for (double v : {t.position_B.x(), t.position_B.y(), t.position_B.z(), t.direction_B.x(),
                     t.direction_B.y(), t.direction_B.z()}) {
      rows += std::to_string(v);
      rows += ',';
    }
    rows += "5,0.02,220],";
  }
  rows.back() = ']';
  const Config custom = LoadConfig(std::nullopt, {rows});
  ASSERT_EQ(custom.scenario.thrusters.size(), 12u);
  for (std::size_t k = 0; k < 12; ++k) {
    EXPECT_EQ(custom.scenario.thrusters[k].position_B, def.scenario.thrusters[k].position_B);
    EXPECT_EQ(custom.scenario.thrusters[k].direction_B, def.scenario.thrusters[k].direction_B);
  }
  const Config q =
      LoadConfig(std::nullopt, {"initial.attitude=[0, 0, 0, 2]", "gyro.bias_deg_h=[3600, 0, 0]"});
  EXPECT_NEAR(q.scenario.q_NB.z(), 1.0, 1e-15);  // (w, x, y, z), normalised
  EXPECT_NEAR(q.scenario.gyro.bias_rad_s.x(), DegToRad(1.0), 1e-18);
}

TEST(ConfigTest, SmallEpsPrWarns) {
  const Config config = LoadConfig(std::nullopt, {"sensor.eps_pr_deg=75"});
  ASSERT_EQ(config.warnings.size(), 1u);
  ExpectContains(config.warnings[0], "79.1066");
}

}  // namespace
}  // namespace heliotrope::io

namespace heliotrope::io {
namespace {

TEST(ConfigTest, IntegersTooBigForADoubleAreReadAsTheNearestOne) {
  // Found by fuzzing: toml++ gives no double for an integer that a double cannot hold
  // exactly, which ended in std::bad_optional_access.
  const Config c = LoadConfig(std::nullopt, {"thrusters.isp_s=4444444444444444220"});
  EXPECT_EQ(c.scenario.thrusters.front().isp_s, 4444444444444444220.0);
  EXPECT_THROW(LoadConfig(std::nullopt, {"thrusters.custom=[[0,0,1, -1,0,0, 5,0.02,"
                                         "4444444444444444220], [1, 2, 3, 4, 5, 6, 7, 8, 9]]"}),
               ConfigError);  // well-formed numbers; the layout itself is refused
}

}  // namespace
}  // namespace heliotrope::io

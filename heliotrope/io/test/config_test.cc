#include "heliotrope/io/config.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "heliotrope/math/angles.h"
#include "heliotrope/testing/scratch.h"

namespace heliotrope::io {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  static const heliotrope::testing::ScratchFolder scratch("config_test");
  const auto path = scratch.path() / name;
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

// Input that is not a configuration at all: shapes that would exhaust the parser's stack,
// files that never end, numbers no double or 64-bit integer holds, megabytes echoed back.
namespace heliotrope::io {
namespace {

std::string Repeat(const std::string& text, std::size_t n) {
  std::string out;
  out.reserve(text.size() * n);
  for (std::size_t k = 0; k < n; ++k) out += text;
  return out;
}

// The error of ParseConfig on `text` (named "doc.toml") and `sets`, or "it loaded".
std::string ParseErrorOf(const std::optional<std::string>& text,
                         const std::vector<std::string>& sets = {}) {
  try {
    if (text) {
      ParseConfig(std::string_view(*text), "doc.toml", sets);
    } else {
      ParseConfig(std::nullopt, "doc.toml", sets);
    }
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "it loaded";
}

TEST(ConfigLimitsTest, DeepKeysAndNestingAreRefusedNamingTheLimitAndTheLine) {
  const std::string parts = fmt::format("more than {} dotted parts", kMaxKeyParts);
  const std::string nested = fmt::format("nested more than {} deep", kMaxNesting);
  struct Case {
    std::string text;
    int line;
    std::string part;
  };
  const std::vector<Case> cases = {
      // A key of 50,000 parts ran off the end of the parser's stack.
      {Repeat("a.", 49999) + "a = 1\n", 1, parts},
      {"# x\n[" + Repeat("a.", 49999) + "a]\n", 2, parts},
      {"\n\n[[" + Repeat("a.", 49999) + "a]]\n", 3, parts},
      {"[sensor]\nx = {" + Repeat("b.", 99) + "b = 1}\n", 2, parts},
      {"a = " + Repeat("[", 100000) + Repeat("]", 100000) + "\n", 1, nested},
      {"a = " + Repeat("{b=", 100000) + "1" + Repeat("}", 100000) + "\n", 1, nested},
      {"a = [\n" + Repeat("[\n", 100) + Repeat("]\n", 100) + "]\n", kMaxNesting + 1, nested},
      {"a = [{b = [{c = " + Repeat("[", 100) + Repeat("]", 100) + "}]}]\n", 1, nested},
      // Empty inline tables and arrays close what they open.
      {"a = [" + Repeat("{}, [], ", 100) + "]\n" + Repeat("b.", 99) + "b = 1\n", 2, parts},
  };
  for (const Case& c : cases) {
    const std::string error = ParseErrorOf(c.text);
    EXPECT_EQ(error.rfind(fmt::format("doc.toml:{}: ", c.line), 0), 0u) << error;
    ExpectContains(error, c.part);
    EXPECT_LT(error.size(), 300u) << error;
  }
  // The same shapes in --set values.
  const std::vector<std::pair<std::string, std::string>> sets = {
      {"sensor.beta_deg=" + Repeat("[", 100000) + Repeat("]", 100000), nested},
      {"sensor.beta_deg=" + Repeat("{a=", 100000) + "1" + Repeat("}", 100000), nested},
      {"sensor.beta_deg={" + Repeat("a.", 50000) + "a=1}", parts},
      {"sensor.beta_deg=1\n" + Repeat("a.", 50000) + "a=1", parts},
  };
  for (const auto& [set, part] : sets) {
    const std::string error = ParseErrorOf(std::nullopt, {set});
    EXPECT_EQ(error.rfind("--set 'sensor.beta_deg=", 0), 0u) << error.substr(0, 300);
    ExpectContains(error, part);
    EXPECT_LT(error.size(), 300u) << error.substr(0, 300);
  }
}

TEST(ConfigLimitsTest, TheDefaultDocumentAndAResolvedListingPassTheCheck) {
  // What `heliotrope config` prints, and what it prints for every key (key = value  # origin),
  // read back as files give the same configuration.
  std::string custom = "thrusters.custom=[";  // the default couples, written out
  for (const auto& t : LoadConfig(std::nullopt, {}).scenario.thrusters) {
    custom +=
        fmt::format("[{}, {}, {}, {}, {}, {}, 5, 0.02, 220],", t.position_B.x(), t.position_B.y(),
                    t.position_B.z(), t.direction_B.x(), t.direction_B.y(), t.direction_B.z());
  }
  custom.back() = ']';
  const std::vector<std::string> sets = {"initial.attitude=[1, 0, 0, 0]", "estimator.name=paper",
                                         custom};
  const Config expected = LoadConfig(std::nullopt, sets);
  std::string listing;
  for (const ResolvedKey& key : expected.resolved) {
    listing += key.key + " = " + key.value + "  # " + key.origin + "\n";
  }
  for (const std::string& text : {std::string(DefaultConfigToml()), listing}) {
    const Config read =
        ParseConfig(text, "doc.toml", text == listing ? std::vector<std::string>{} : sets);
    ASSERT_EQ(read.resolved.size(), expected.resolved.size());
    for (std::size_t k = 0; k < read.resolved.size(); ++k) {
      EXPECT_EQ(read.resolved[k].value, expected.resolved[k].value) << read.resolved[k].key;
    }
  }
}

TEST(ConfigLimitsTest, ShapesAtTheLimitsReachTheSchema) {
  // A key of kMaxKeyParts parts and arrays kMaxNesting deep are read, and then refused by
  // the schema (no key has more than two parts, no array is nested more than two deep).
  const std::string key = Repeat("a.", kMaxKeyParts - 1) + "a";
  ExpectContains(ParseErrorOf(key + " = 1\n"), "unknown key 'a'");
  ExpectContains(ParseErrorOf("[" + key + "]\n"), "unknown key");
  const std::string deep = Repeat("[", kMaxNesting) + Repeat("]", kMaxNesting);
  ExpectContains(ParseErrorOf("[sensor]\nbeta_deg = " + deep + "\n"), "must be a number");
  ExpectContains(ParseErrorOf(std::nullopt, {"sensor.beta_deg=" + deep}), "must be a number");
}

TEST(ConfigLimitsTest, StringsAndCommentsDoNotCount) {
  const std::string brackets = Repeat("[{", 1000);
  const std::string dots = Repeat("a.", 1000);
  const std::vector<std::string> texts = {
      "# " + brackets + dots + "\n[estimator]\nname = \"" + brackets + dots + "\"\n",
      "[estimator]\nname = '" + brackets + "' # " + dots + "\n",
      "[estimator]\nname = \"\"\"\n" + brackets + "\n" + dots + " = 1\n\"\"\"\n",
      "[estimator]\nname = '''" + brackets + "\n''" + dots + "'''\n",
      "[estimator]\nname = \"\\\"" + brackets + "\\\\\\\"\"  # " + dots + "\n",
      "[estimator]\nname = \"\"\"a\\\"\"\"" + brackets + "\"\"\"\"\n",
      "[\"estimator\"]\n\"name\" = \"" + dots + "\"\n",
  };
  for (const std::string& text : texts) {
    const std::string error = ParseErrorOf(text);
    SCOPED_TRACE(text.substr(0, 200));
    ExpectContains(error, "doc.toml:");
    ExpectContains(error, "estimator.name");
    ExpectContains(error, "one of: paper");
  }
  // A string stops at the end of its line, as in TOML: what follows counts.
  ExpectContains(ParseErrorOf("a = \"open\n" + Repeat("a.", 100) + "a = 1\n"), "doc.toml:2: ");
  // After a multi-line string closes with extra quotes, the rest counts again.
  ExpectContains(ParseErrorOf("a = \"\"\"x\"\"\"\"\"\nb = " + Repeat("[", 100) + "\n"),
                 "doc.toml:2: ");
}

TEST(ConfigLimitsTest, DocumentsAndSetValuesOverTheSizeLimitAreRefused) {
  const std::string limit = fmt::format("at most {} bytes", kMaxConfigBytes);
  const std::string big = Repeat("# comment\n", kMaxConfigBytes / 10 + 1);
  ASSERT_GT(big.size(), kMaxConfigBytes);
  const std::string error = ParseErrorOf(big);
  ExpectContains(error, "doc.toml: ");
  ExpectContains(error, limit);
  const std::string file = WriteTemp("big.toml", big);
  ExpectContains(ErrorOf(file, {}), "--config " + file + ": ");
  ExpectContains(ErrorOf(file, {}), limit);
  const std::string set_error =
      ParseErrorOf(std::nullopt, {"estimator.name=" + std::string(kMaxConfigBytes + 1, 'x')});
  ExpectContains(set_error, limit);
  EXPECT_LT(set_error.size(), 300u);
  // Just below the limit is read.
  const std::string fits = big.substr(0, kMaxConfigBytes - 100) + "\n[sensor]\nbeta_deg = 60\n";
  EXPECT_EQ(ParseErrorOf(fits), "it loaded");
}

TEST(ConfigLimitsTest, OnlyRegularFilesAreRead) {
  namespace fs = std::filesystem;
  static const heliotrope::testing::ScratchFolder scratch("config_limits");
  const fs::path& dir = scratch.path();
  const std::string fifo = (dir / "fifo.toml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string socket_path = (dir / "socket.toml").string();
  const int sock = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(sock, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  ASSERT_LT(socket_path.size(), sizeof(address.sun_path));
  std::memcpy(address.sun_path, socket_path.c_str(), socket_path.size() + 1);
  ASSERT_EQ(::bind(sock, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/dev/zero", "it is a character device"},
      {"/dev/urandom", "it is a character device"},
      {"/dev/null", "it is a character device"},
      {fifo, "it is a FIFO"},  // and the open does not wait for a writer
      {socket_path, "it is a socket"},
      {dir.string(), "it is a folder"},
  };
  for (const auto& [path, part] : cases) {
    const std::string error = ErrorOf(path, {});
    ExpectContains(error, "--config " + path + ": cannot read the file: " + part);
    ExpectContains(error, "a regular TOML file is needed");
  }
  ::close(sock);
  fs::remove_all(dir);
}

TEST(ConfigLimitsTest, NumbersBeyondADoubleOrA64BitIntegerAreOutOfRange) {
  const std::vector<std::pair<std::string, std::string>> sets = {
      {"sensor.beta_deg=1e400", "1e400"},
      {"sensor.beta_deg=-1e400", "-1e400"},
      {"sensor.beta_deg=+1_0e4_00", "+1_0e4_00"},
      {"initial.rate_deg_s=[0, 1e400, 0]", "1e400"},
      {"thrusters.custom=[[0,1,0, 0,0,1, 5,0.02,1.5e309]]", "1.5e309"},
      {"campaign.cases=99999999999999999999", "99999999999999999999"},
      {"campaign.seed=9223372036854775808", "9223372036854775808"},
      {"campaign.seed=-9223372036854775809", "-9223372036854775809"},
  };
  for (const auto& [set, token] : sets) {
    const std::string error = ParseErrorOf(std::nullopt, {set});
    ExpectContains(error, "--set '" + set + "': ");
    ExpectContains(error, token + " is not allowed: out of range");
    EXPECT_EQ(error.find("string"), std::string::npos) << error;
  }
  ExpectContains(ParseErrorOf("[sensor]\n\nbeta_deg = 1e400\n"),
                 "doc.toml:3: sensor.beta_deg: 1e400 is not allowed: out of range");
  ExpectContains(ParseErrorOf("[campaign]\ncases = 99999999999999999999\n"),
                 "doc.toml:2: campaign.cases: 99999999999999999999 is not allowed: out of range");
  ExpectContains(ParseErrorOf("initial.rate_deg_s = [\n0,\n0,\n-1e999]\n"),
                 "doc.toml:4: initial.rate_deg_s: -1e999 is not allowed: out of range");
  // The largest of each still reads; a number too small for a double reads as 0.
  EXPECT_EQ(ParseConfig(std::nullopt, "", {"campaign.seed=9223372036854775807"}).campaign_seed,
            9223372036854775807u);
  ExpectContains(ParseErrorOf(std::nullopt, {"sensor.beta_deg=1.7976931348623157e308"}),
                 "sensor.beta_deg = 1.7976931348623157e+308 is not allowed");
  ExpectContains(ParseErrorOf(std::nullopt, {"sensor.beta_deg=1e-400"}),
                 "sensor.beta_deg = 0 is not allowed");
}

TEST(ConfigLimitsTest, ASetValueThatIsNotValidTomlSaysSoInsteadOfCallingItAString) {
  const std::vector<std::pair<std::string, std::string>> sets = {
      {"campaign.cases=010", "leading zero"},       {"initial.rate_deg_s=[1,2", "not valid TOML"},
      {"estimator.name=\"paper", "not valid TOML"}, {"sensor.beta_deg=5.", "not valid TOML"},
      {"sensor.beta_deg=-x", "not valid TOML"},
  };
  for (const auto& [set, part] : sets) {
    const std::string error = ParseErrorOf(std::nullopt, {set});
    ExpectContains(error, "--set '" + set + "': ");
    ExpectContains(error, part);
    EXPECT_EQ(error.find("a string"), std::string::npos) << error;
  }
  // A bare word is still a string.
  ExpectContains(ParseErrorOf(std::nullopt, {"sensor.beta_deg=steep"}), "got a string");
  EXPECT_EQ(ParseConfig(std::nullopt, "", {"estimator.name=model"}).estimator_name, "model");
  // TOML's hexadecimal is a number, read exactly.
  EXPECT_EQ(ParseConfig(std::nullopt, "", {"campaign.cases=0x10"}).cases, 16);
}

TEST(ConfigLimitsTest, EchoedValuesAreCutToAFewDozenCharacters) {
  const std::string huge(1000000, 'x');
  const std::vector<std::string> sets = {
      "sensor.beta_deg=" + huge,
      "estimator.name=" + huge,
      "sensor." + huge + "=1",
      "sensor.beta_deg=[" + Repeat("1,", 100000) + "1]",
      "initial.rate_deg_s=[" + Repeat("1,", 100000) + "1]",
  };
  for (const std::string& set : sets) {
    const std::string error = ParseErrorOf(std::nullopt, {set});
    EXPECT_LT(error.size(), 500u) << error.substr(0, 1000);
    ExpectContains(error, "--set '" + set.substr(0, 10));
    ExpectContains(error, fmt::format("({} bytes)", set.size()));
  }
  const std::string file = ParseErrorOf("[estimator]\nname = \"" + huge + "\"\n");
  EXPECT_LT(file.size(), 500u) << file.substr(0, 1000);
  ExpectContains(file, "doc.toml:2: estimator.name = ");
}

}  // namespace
}  // namespace heliotrope::io

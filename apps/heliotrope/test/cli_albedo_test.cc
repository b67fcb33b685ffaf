// `heliotrope albedo`: one geometry's reflected and direct currents, as JSON and as text.

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "apps/heliotrope/test/cli_run.h"

namespace heliotrope::cli_test {
namespace {

std::vector<double> Field(const nlohmann::json& j, const char* key) {
  return j.at(key).get<std::vector<double>>();
}

// The body below face 2 (−Z), the Sun on the boresight: the terminator through the nadir.
const std::string kHalfMoon =
    "albedo --body moon --altitude-km 100 --nadir-s 0,0,-1 --sun-s 1,0,0 --json";

TEST(CliAlbedoTest, JsonHoldsBothCurrentsAndTheLitFraction) {
  const Result r = RunCli(kHalfMoon);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("body"), "moon");
  EXPECT_EQ(j.at("albedo").get<double>(), 0.12);
  EXPECT_NEAR(j.at("lit_visible_fraction").get<double>(), 0.5, 1e-9);
  const auto albedo = Field(j, "albedo_currents"), direct = Field(j, "direct_currents");
  ASSERT_EQ(albedo.size(), 4u);
  ASSERT_EQ(direct.size(), 4u);
  // The Sun on the boresight lights the four faces alike: cos β each.
  for (double i : direct) EXPECT_NEAR(i, std::cos(std::atan(std::sqrt(6.0))), 1e-12);
  // Face 2 looks down at the body, face 1 away from it; 3 and 4 are mirror images.
  EXPECT_GT(albedo[1], albedo[2]);
  EXPECT_EQ(albedo[0], 0.0);
  EXPECT_NEAR(albedo[2], albedo[3], 1e-12);
  EXPECT_GT(albedo[2], 0.0);
  // The currents scale with the reflectance.
  const auto twice = nlohmann::json::parse(RunCli(kHalfMoon + " --set albedo.moon=0.24").out);
  for (int n = 0; n < 4; ++n) EXPECT_NEAR(Field(twice, "albedo_currents")[n], 2 * albedo[n], 1e-15);
}

TEST(CliAlbedoTest, ABodyBehindTheSensorGivesNothingAndTextSaysSo) {
  const Result r = RunCli("albedo --body earth --altitude-km 500 --nadir-s -1,0,0 --sun-s 1,0,0");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("earth (albedo 0.3) 500 km below"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("i1    0 "), std::string::npos) << r.out;
}

TEST(CliAlbedoTest, BadOptionsAreUsageErrors) {
  const std::string geometry = " --nadir-s 0,0,-1 --sun-s 1,0,0";
  ExpectUsageError("albedo --body mars --altitude-km 100" + geometry, {"--body", "mars"});
  ExpectUsageError("albedo --body moon --altitude-km 0" + geometry, {"--altitude-km 0"});
  ExpectUsageError("albedo --body moon --altitude-km nan" + geometry, {"--altitude-km"});
  ExpectUsageError("albedo --body moon --altitude-km 100 --nadir-s 0,0,0 --sun-s 1,0,0",
                   {"--nadir-s '0,0,0'", "zero"});
  ExpectUsageError("albedo --body moon --altitude-km 100 --nadir-s 0,0,-1 --sun-s 1,0",
                   {"--sun-s '1,0'", "three numbers"});
  ExpectUsageError("albedo --body moon --altitude-km 100" + geometry + " --set albedo.moon=1.5",
                   {"albedo.moon = 1.5"});
  ExpectUsageError("albedo --altitude-km 100" + geometry, {"--body"});
}

// albedo-orbit: the CSV's columns and one row per step of the period, and its refusals.
TEST(CliAlbedoTest, AlbedoOrbitWritesTheOrbitsRows) {
  const std::string out = ::testing::TempDir() + "/albedo_orbit.csv";
  const Result r = RunCli("albedo-orbit --set orbit.central_body=moon --step-s 600 --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("in any attitude"), std::string::npos) << r.out;
  std::ifstream file(out);
  std::string header, line;
  std::getline(file, header);
  EXPECT_EQ(header.rfind("t_s,sun_zenith_deg,sun_fraction,lit_visible_fraction,hold_1,hold_2,hold_3,"
                         "hold_4,hold_max,worst,dark_threshold,", 0),
            0u);
  EXPECT_NE(header.find("err_paper_deg,err_paper_thr_deg"), std::string::npos);
  int rows = 0;
  while (std::getline(file, line)) ++rows;
  EXPECT_EQ(rows, 12);  // 0, 600, ..., 6600 s of the 7,067.5 s period
  ExpectUsageError("albedo-orbit --step-s 30", {"orbit.central_body"});
  ExpectUsageError("albedo-orbit --set orbit.central_body=moon --step-s 0", {"--step-s"});
}

}  // namespace
}  // namespace heliotrope::cli_test

// `heliotrope environment`: Luna-25's 100 km circular polar lunar orbit, set by --set.

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

#include "apps/heliotrope/test/cli_run.h"

namespace heliotrope::cli_test {
namespace {

const std::string kLunar =
    "environment --set orbit.central_body=moon --set orbit.semi_major_axis_km=1837.4 "
    "--set orbit.eccentricity=0 --set orbit.inclination_deg=90 "
    "--set 'orbit.epoch_utc=\"2023-08-21T12:00:00Z\"'";

TEST(CliEnvironmentTest, JsonSumsToTheDurationOverOnePeriod) {
  const Result r = RunCli(kLunar + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double period = j.at("period_s");
  EXPECT_NEAR(period, 2.0 * M_PI * std::sqrt(std::pow(1837.4, 3) / 4902.800066), 1e-6);
  const double sum = j.at("sunlit_s").get<double>() + j.at("penumbra_s").get<double>() +
                     j.at("umbra_s").get<double>();
  EXPECT_NEAR(sum, period, 1e-6);
  // One eclipse per orbit (two pieces if one is under way at the start), about 40 % of it.
  const long eclipses = j.at("eclipses");
  EXPECT_GE(eclipses, 1);
  EXPECT_LE(eclipses, 2);
  EXPECT_GT(j.at("umbra_s").get<double>(), 0.2 * period);
  EXPECT_LT(j.at("umbra_s").get<double>(), 0.45 * period);
  EXPECT_LT(j.at("penumbra_s").get<double>(), 0.01 * period);
}

TEST(CliEnvironmentTest, CsvHasItsHeaderAndOneRowPerStep) {
  const fs::path csv = TempDir() / "environment.csv";
  const Result r = RunCli(kLunar + " --duration-s 3000 --step-s 20 --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream text(Slurp(csv));
  std::string header, line;
  std::getline(text, header);
  EXPECT_EQ(header,
            "t_s,r_x_km,r_y_km,r_z_km,sun_x,sun_y,sun_z,sun_distance_au,sun_fraction,"
            "occulting_body");
  int rows = 0;
  while (std::getline(text, line)) {
    ++rows;
    EXPECT_TRUE(line.ends_with(",none") || line.ends_with(",moon")) << line;
  }
  EXPECT_EQ(rows, 151);  // 0, 20, ..., 3000 s
  // Ten days at a coarse step: also fine.
  EXPECT_EQ(RunCli(kLunar + " --duration-s 864000 --step-s 600 --json").status, 0);
}

TEST(CliEnvironmentTest, BadOptionsAreUsageErrors) {
  ExpectUsageError("environment", {"no orbit", "orbit.central_body"});
  ExpectUsageError("environment --set orbit.central_body=mars", {"orbit.central_body", "mars"});
  ExpectUsageError(kLunar + " --step-s 0", {"--step-s"});
  ExpectUsageError(kLunar + " --step-s nan", {"--step-s"});
  ExpectUsageError(kLunar + " --duration-s -5", {"--duration-s"});
  ExpectUsageError(kLunar + " --duration-s 1000 --step-s 1e-6", {"--step-s"});
  ExpectUsageError(kLunar + " --set orbit.eccentricity=0.2",
                   {"orbit.semi_major_axis_km = 1837.4 is not allowed", "(e = 0.2)"});
  ExpectUsageError(kLunar + " --out /nonexistent/dir/e.csv", {"/nonexistent/dir/e.csv"});
}

}  // namespace
}  // namespace heliotrope::cli_test

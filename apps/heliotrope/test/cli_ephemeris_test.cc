// `heliotrope ephemeris`: the documented JSON keys, a unit vector, distances of the Sun and
// the Moon that their orbits allow, and the usual usage error for a bad --utc.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/heliotrope/test/cli_run.h"

namespace {

using namespace heliotrope::cli_test;

constexpr double kAuKm = 149597870.700;

double Norm(const nlohmann::json& v) {
  return std::hypot(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
}

TEST(CliEphemerisTest, JsonHasTheDocumentedKeysAndSaneValues) {
  const Result r = RunCli("ephemeris --utc 2023-08-21T12:00:00Z --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"utc", "tdb_jd", "sun_km", "moon_km", "sun_from_moon_unit",
                          "sun_distance_from_moon_au"}) {
    EXPECT_TRUE(j.contains(key)) << key << " missing from " << r.out;
  }
  ASSERT_EQ(j.size(), 6u) << r.out;
  EXPECT_EQ(j["utc"], "2023-08-21T12:00:00Z");
  // JD 2460178.0 is 2023-08-21 12:00 TDB; UTC is 69.184 s (+ TDB − TT, < 2 ms) behind.
  EXPECT_NEAR(j["tdb_jd"].get<double>(), 2460178.0 + 69.184 / 86400.0, 1e-6);
  EXPECT_NEAR(Norm(j["sun_from_moon_unit"]), 1.0, 1e-12);
  // The Earth's orbit: 0.983..1.017 AU; the Moon's: 356,000..407,000 km.
  const double sun_au = Norm(j["sun_km"]) / kAuKm;
  EXPECT_GT(sun_au, 0.983);
  EXPECT_LT(sun_au, 1.017);
  EXPECT_GT(Norm(j["moon_km"]), 356000.0);
  EXPECT_LT(Norm(j["moon_km"]), 407000.0);
  // From the Moon the Sun is within a Moon distance of where the Earth sees it.
  EXPECT_NEAR(j["sun_distance_from_moon_au"].get<double>(), sun_au, 407000.0 / kAuKm);
}

TEST(CliEphemerisTest, TextNamesTheBodies) {
  const Result r = RunCli("ephemeris --utc 2023-08-21T12:00:00+00:00");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Sun  from the Earth"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Moon from the Earth"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Sun  from the Moon"), std::string::npos) << r.out;
}

TEST(CliEphemerisTest, ABadInstantIsAUsageError) {
  ExpectUsageError("ephemeris", {"--utc"});
  ExpectUsageError("ephemeris --utc 2023-13-01T00:00:00Z --json",
                   {"--utc", "2023-13-01T00:00:00Z", "month", "YYYY-MM-DDThh:mm:ss"});
  ExpectUsageError("ephemeris --utc 2023-08-21T12:00:00", {"--utc", "Z or +00:00"});
  ExpectUsageError("ephemeris --utc 1800-01-01T00:00:00Z", {"1900..2100"});
}

}  // namespace

#include "heliotrope/environment/environment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/environment/ephemeris.h"
#include "heliotrope/environment/orbit.h"
#include "heliotrope/environment/time_scales.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::environment {
namespace {

OrbitParams Lunar() {
  OrbitParams p;
  p.central_body = "moon";
  return p;
}

// The field of the ParameterError that validating `p` throws, or "" if none.
std::string RefusedField(const OrbitParams& p) {
  try {
    ValidateOrbitParams(p);
  } catch (const ParameterError& error) {
    return error.field();
  }
  return "";
}

TEST(EnvironmentTest, BodyNamesRoundTrip) {
  for (Body body : {Body::kNone, Body::kMoon, Body::kEarth}) {
    OrbitParams p;
    p.central_body = std::string(BodyName(body));
    EXPECT_EQ(CentralBody(p), body);
  }
}

TEST(EnvironmentTest, ValidationNamesTheMember) {
  EXPECT_EQ(RefusedField(OrbitParams{}), "");
  EXPECT_EQ(RefusedField(Lunar()), "");
  OrbitParams p = Lunar();
  p.central_body = "mars";
  EXPECT_EQ(RefusedField(p), "orbit.central_body");
  p = Lunar();
  p.eccentricity = 1.0;
  EXPECT_EQ(RefusedField(p), "orbit.eccentricity");
  p = Lunar();
  p.inclination_rad = NAN;
  EXPECT_EQ(RefusedField(p), "orbit.inclination_rad");
  p = Lunar();
  p.raan_rad = INFINITY;
  EXPECT_EQ(RefusedField(p), "orbit.raan_rad");
  p = Lunar();
  p.epoch_utc = "2023-08-21 12:00";
  EXPECT_EQ(RefusedField(p), "orbit.epoch_utc");
  p = Lunar();
  p.epoch_utc = "2150-01-01T00:00:00Z";
  EXPECT_EQ(RefusedField(p), "orbit.epoch_utc");
  p = Lunar();
  p.epoch_offset_s = 90.0 * 365.25 * 86400.0;  // past 2100
  EXPECT_EQ(RefusedField(p), "orbit.epoch_offset_s");
  // The periapsis a (1 - e) below the surface: 1837.4 * 0.9 < 1737.4 km.
  p = Lunar();
  p.eccentricity = 0.1;
  EXPECT_EQ(RefusedField(p), "orbit.semi_major_axis_km");
  p.central_body = "earth";
  p.semi_major_axis_km = 6378.0;
  p.eccentricity = 0.0;
  EXPECT_EQ(RefusedField(p), "orbit.semi_major_axis_km");
  p.semi_major_axis_km = 6800.0;
  EXPECT_EQ(RefusedField(p), "");
  EXPECT_THROW(MakeEnvironment(Lunar(), NAN), ParameterError);
}

TEST(EnvironmentTest, NoneBuildsNoEnvironment) {
  EXPECT_EQ(MakeEnvironment(OrbitParams{}, 600.0), nullptr);
  OrbitParams bad;
  bad.eccentricity = 2.0;
  EXPECT_THROW(MakeEnvironment(bad, 600.0), ParameterError);
}

// For an orbit that passes ValidateOrbitParams the unchecked builder builds the same world.
TEST(EnvironmentTest, TheUncheckedBuilderBuildsTheSameEnvironment) {
  EXPECT_EQ(MakeEnvironmentUnchecked(OrbitParams{}, 600.0), nullptr);
  OrbitParams p = Lunar();
  p.epoch_offset_s = 3000.0;
  p.true_anomaly_rad = 1.1;
  const auto checked = MakeEnvironment(p, 7200.0);
  const auto unchecked = MakeEnvironmentUnchecked(p, 7200.0);
  ASSERT_NE(unchecked, nullptr);
  for (const double t_s : {0.0, 1234.5, 7200.0}) {
    const SunSample a = checked->At(t_s), b = unchecked->At(t_s);
    EXPECT_EQ(a.sun_N, b.sun_N);
    EXPECT_EQ(a.r_N_km, b.r_N_km);
    EXPECT_EQ(a.distance_au, b.distance_au);
    EXPECT_EQ(a.fraction, b.fraction);
  }
}

// The spacecraft follows the Kepler orbit from epoch_utc (offset included); the Sun is the
// ephemeris' seen from the spacecraft.
TEST(EnvironmentTest, OrbitAndSunAreTheirSources) {
  OrbitParams p = Lunar();
  p.epoch_offset_s = 5000.0;
  p.true_anomaly_rad = 0.7;
  const auto world = MakeEnvironment(p, 7200.0);
  ASSERT_NE(world, nullptr);
  const KeplerOrbit orbit(p, kMoonMuKm3S2);
  const Instant start = AddSeconds(ParseUtc(p.epoch_utc), p.epoch_offset_s);
  for (double t : {0.0, 0.1, 1234.5, 7200.0}) {
    const SunSample s = world->At(t);
    const Eigen::Vector3d r = orbit.At(p.epoch_offset_s + t).r_km;
    EXPECT_LT((s.r_N_km - r).norm(), 1e-9) << t;
    const BodyStates b = GeocentricBodies(AddSeconds(start, t));
    const Eigen::Vector3d sun = b.sun_km - (b.moon_km + r);
    EXPECT_LT(AngleBetween(s.sun_N, sun), 1e-9) << t;  // the table: below 1 m at 1 AU
    EXPECT_NEAR(s.sun_N.norm(), 1.0, 1e-15);
    EXPECT_NEAR(s.distance_au, sun.norm() / kAuKm, 1e-9);
    EXPECT_NEAR(s.distance_au, 1.0, 0.02);
  }
}

// Along an orbit: in shadow only on the far side from the Sun, and then by the Moon; in deep
// shadow somewhere (the default polar orbit in August 2023 sees an eclipse each orbit).
TEST(EnvironmentTest, ShadowOnlyBehindTheMoon) {
  const auto world = MakeEnvironment(Lunar(), 7200.0);
  int umbra = 0;
  for (double t = 0.0; t <= 7200.0; t += 5.0) {
    const SunSample s = world->At(t);
    ASSERT_TRUE(s.fraction >= 0.0 && s.fraction <= 1.0) << t;
    EXPECT_NEAR(IrradianceScale(s), s.fraction / (s.distance_au * s.distance_au), 1e-15);
    if (s.r_N_km.dot(s.sun_N) > 0.0) {
      EXPECT_EQ(s.fraction, 1.0) << t;
    }
    EXPECT_EQ(s.occulting, s.fraction < 1.0 ? Body::kMoon : Body::kNone) << t;
    umbra += s.fraction == 0.0;
  }
  EXPECT_GT(umbra, 0);
}

// About the Earth, in a low orbit: the Earth's shadow, and the Moon from the ephemeris.
TEST(EnvironmentTest, EarthOrbitIsShadowedByTheEarth) {
  OrbitParams p;
  p.central_body = "earth";
  p.semi_major_axis_km = 6778.0;
  p.inclination_rad = DegToRad(51.6);
  const auto world = MakeEnvironment(p, 6000.0);
  int shadow = 0;
  for (double t = 0.0; t <= 6000.0; t += 10.0) {
    const SunSample s = world->At(t);
    if (s.fraction < 1.0) {
      ++shadow;
      EXPECT_EQ(s.occulting, Body::kEarth);
      EXPECT_LT(s.r_N_km.dot(s.sun_N), 0.0);
    }
  }
  EXPECT_GT(shadow, 0);
}

}  // namespace
}  // namespace heliotrope::environment

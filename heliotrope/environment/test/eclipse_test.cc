#include "heliotrope/environment/eclipse.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "heliotrope/environment/orbit.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::environment {
namespace {

using testing::UniformReal;

// The overlap of the disc of radius r1 at the origin and that of radius r2 at (d, 0), by the
// midpoint rule over x of the overlap of the two chords at x: an independent truth.
double NumericOverlap(double r1, double r2, double d) {
  constexpr int kN = 200000;
  const double h = 2.0 * r1 / kN;
  double sum = 0.0;
  for (int k = 0; k < kN; ++k) {
    const double x = -r1 + (k + 0.5) * h;
    const double u = r2 * r2 - (x - d) * (x - d);
    if (u <= 0.0) continue;
    sum += 2.0 * std::min(std::sqrt(r1 * r1 - x * x), std::sqrt(u));
  }
  return sum * h;
}

constexpr double kSunRad = 0.004654;  // [rad] the Sun's angular radius at 1 AU

TEST(DiscOverlapTest, MatchesNumericIntegration) {
  for (const auto& [r1, r2, d] : {std::tuple{1.0, 1.0, 1.0}, {1.0, 1.0, 0.3}, {1.0, 2.5, 2.0},
                                  {1.0, 0.4, 1.1}, {1.0, 100.0, 100.5}, {2.0, 1.0, 1.2}}) {
    EXPECT_NEAR(DiscOverlapArea(r1, r2, d), NumericOverlap(r1, r2, d), 1e-6 * r1 * r1)
        << r1 << " " << r2 << " " << d;
    EXPECT_DOUBLE_EQ(DiscOverlapArea(r1, r2, d), DiscOverlapArea(r2, r1, d));
  }
  // Equal discs one radius apart: r² (2π/3 - sqrt(3)/2).
  EXPECT_NEAR(DiscOverlapArea(1.0, 1.0, 1.0), 2.0 * kPi / 3.0 - std::sqrt(3.0) / 2.0, 1e-15);
}

TEST(DiscOverlapTest, TangencyAndContainmentAreExact) {
  EXPECT_EQ(DiscOverlapArea(1.0, 2.0, 3.0), 0.0);
  EXPECT_EQ(DiscOverlapArea(1.0, 2.0, 5.0), 0.0);
  EXPECT_EQ(DiscOverlapArea(1.0, 3.0, 2.0), kPi);
  EXPECT_EQ(DiscOverlapArea(1.0, 3.0, 0.0), kPi);
  EXPECT_EQ(DiscOverlapArea(1.0, 1.0, 0.0), kPi);
  EXPECT_EQ(DiscOverlapArea(0.0, 1.0, 0.5), 0.0);
  // Just inside the contacts: tiny, not NaN, not negative.
  for (double d : {3.0 - 1e-12, 2.0 + 1e-12, 2.0 + 1e-15}) {
    const double a = DiscOverlapArea(1.0, 3.0, d);
    EXPECT_TRUE(std::isfinite(a));
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, kPi);
  }
}

TEST(VisibleFractionTest, FullNoneAndAnnular) {
  EXPECT_EQ(VisibleFraction(kSunRad, 0.3, 0.5), 1.0);          // far off
  EXPECT_EQ(VisibleFraction(kSunRad, 0.3, 0.2), 0.0);          // deep umbra
  EXPECT_EQ(VisibleFraction(kSunRad, kSunRad, 0.0), 0.0);      // total, just
  // Annular: the body's disc inside the Sun's hides (r_b / r_s)² of it.
  const double rb = 0.9 * kSunRad;
  for (double d : {0.0, 0.05 * kSunRad, 0.1 * kSunRad - 1e-12}) {
    EXPECT_NEAR(VisibleFraction(kSunRad, rb, d), 1.0 - 0.81, 1e-15);
  }
}

// The limb of a body disc much larger than the Sun's through the Sun's centre: the body lies
// on one side of the limb's tangent there, so it hides at most half, and the gap between the
// tangent and the limb within the Sun's disc (y² / 2 r_b, integrated: r_s³ / 3 r_b) bounds how
// much less: 0.5 <= fraction <= 0.5 + r_s / (3π r_b). In the limit, exactly half.
TEST(VisibleFractionTest, HalfAtTheLimbOfALargeBody) {
  for (double ratio : {10.0, 100.0, 1e4, 1e6}) {
    const double rb = ratio * kSunRad;
    const double f = VisibleFraction(kSunRad, rb, rb);
    EXPECT_GE(f, 0.5) << ratio;
    EXPECT_LE(f, 0.5 + 1.0 / (3.0 * kPi * ratio) * 1.01) << ratio;
    EXPECT_GE(f, 0.5 + 1.0 / (3.0 * kPi * ratio) * 0.99) << ratio;  // the bound is tight
  }
}

RC_GTEST_PROP(VisibleFractionProperty, InUnitIntervalAndMonotonicInSeparation, ()) {
  const double rs = *UniformReal(1e-4, 0.01);
  const double rb = rs * *UniformReal(0.05, 300.0);
  const double d1 = (rs + rb) * *UniformReal(0.0, 1.2);
  const double d2 = d1 + (rs + rb) * *UniformReal(0.0, 0.1);
  const double f1 = VisibleFraction(rs, rb, d1), f2 = VisibleFraction(rs, rb, d2);
  RC_ASSERT(f1 >= 0.0 && f1 <= 1.0);
  RC_ASSERT(f2 >= f1 - 1e-9);
  if (d1 >= rs + rb) RC_ASSERT(f1 == 1.0);
  if (d1 <= rb - rs) RC_ASSERT(f1 == 0.0);
}

// Any disc behind any body, from positions: the angular form's fraction for the discs' angular
// radii and separation (the Earth behind the Moon seen from lunar orbit, say), with the
// position form's shortcuts exact — 1 apart, 0 hidden whole — and nothing hidden by a body
// farther than the disc.
RC_GTEST_PROP(VisibleFractionProperty, ADiscBehindABodyFromPositions, ()) {
  const double disc_radius_km = *UniformReal(1000.0, 10000.0), disc_d = *UniformReal(1e5, 1e6);
  const double body_radius_km = *UniformReal(500.0, 3000.0);
  const double body_d = body_radius_km * *UniformReal(1.05, 20.0);  // outside the body
  const double disc_r = std::asin(disc_radius_km / disc_d), body_r = std::asin(body_radius_km / body_d);
  const double separation = (disc_r + body_r) * *UniformReal(0.0, 1.3);
  const Eigen::Vector3d disc = disc_d * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d body =
      body_d * Eigen::Vector3d(std::cos(separation), std::sin(separation), 0.0);
  const double f = VisibleFraction(disc, disc_radius_km, body, body_radius_km);
  RC_ASSERT(std::abs(f - VisibleFraction(disc_r, body_r, separation)) <= 1e-9);
  if (separation > (disc_r + body_r) * 1.0000001) RC_ASSERT(f == 1.0);
  if (separation < (body_r - disc_r) * 0.9999999) RC_ASSERT(f == 0.0);
  RC_ASSERT(VisibleFraction(body, body_radius_km, disc, disc_radius_km) == 1.0);
}

TEST(OccultTest, FullDiscNoneAndWhichBody) {
  const Eigen::Vector3d sun = kAuKm * Eigen::Vector3d::UnitX();
  // 100 km above the Moon, on its day side: the Moon behind the spacecraft.
  const Eigen::Vector3d moon = -1837.4 * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d earth(384400.0, 0.0, 0.0);  // the Earth towards the Sun, far: small
  Occultation o = Occult(sun, moon, Eigen::Vector3d(0.0, 384400.0, 0.0));
  EXPECT_EQ(o.fraction, 1.0);
  EXPECT_EQ(o.occulting, Body::kNone);
  // On the night side: deep in the Moon's umbra.
  o = Occult(sun, -moon, Eigen::Vector3d(0.0, 384400.0, 0.0));
  EXPECT_EQ(o.fraction, 0.0);
  EXPECT_EQ(o.occulting, Body::kMoon);
  // The Earth straight ahead hides the whole Sun (its disc of 0.95 deg covers 0.27 deg).
  o = Occult(sun, moon, earth);
  EXPECT_EQ(o.fraction, 0.0);
  EXPECT_EQ(o.occulting, Body::kEarth);
  // The Earth half over the Sun and the Moon a little: the Earth hides more.
  const double earth_rad = std::asin(kEarthRadiusKm / 384400.0);
  const Eigen::Vector3d earth_at_limb =
      384400.0 * Eigen::Vector3d(std::cos(earth_rad), std::sin(earth_rad), 0.0);
  o = Occult(sun, moon, earth_at_limb);
  EXPECT_EQ(o.occulting, Body::kEarth);
  EXPECT_GT(o.fraction, 0.4);
  EXPECT_LT(o.fraction, 0.6);
  // A body beyond the Sun hides nothing.
  EXPECT_EQ(VisibleFraction(sun, 2.0 * sun, kEarthRadiusKm), 1.0);
}

// A circular orbit with the Sun in its plane: the cylindrical shadow lasts
// (T / π) asin(R / a); the conical umbra is shorter, umbra + penumbra longer, each within 2 %.
TEST(OccultTest, EclipseLengthOfACircularOrbitAgainstTheCylindricalShadow) {
  for (const auto& [a, mu, radius, central] :
       {std::tuple{1837.4, kMoonMuKm3S2, kMoonRadiusKm, Body::kMoon},
        {1737.4 + 1000.0, kMoonMuKm3S2, kMoonRadiusKm, Body::kMoon},
        {6378.1366 + 400.0, kEarthMuKm3S2, kEarthRadiusKm, Body::kEarth}}) {
    OrbitParams p;
    p.semi_major_axis_km = a;
    p.inclination_rad = 0.0;
    const KeplerOrbit orbit(p, mu);
    const Eigen::Vector3d sun_N = kAuKm * Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0.0);
    const Eigen::Vector3d far(1e9, 1e9, 1e9);  // the other body, out of the way
    const double dt = 0.05;
    double umbra = 0.0, shadow = 0.0;
    for (double t = 0.0; t < orbit.period_s(); t += dt) {
      const Eigen::Vector3d r = orbit.At(t).r_km;
      const Occultation o = central == Body::kMoon ? Occult(sun_N - r, -r, far)
                                                   : Occult(sun_N - r, far, -r);
      if (o.fraction < 1.0) {
        shadow += dt;
        EXPECT_EQ(o.occulting, central);
      }
      if (o.fraction == 0.0) umbra += dt;
    }
    const double cylinder = orbit.period_s() / kPi * std::asin(radius / a);
    EXPECT_LT(umbra, cylinder) << a;
    EXPECT_GT(shadow, cylinder) << a;
    EXPECT_GT(umbra, 0.98 * cylinder) << a;
    EXPECT_LT(shadow, 1.02 * cylinder) << a;
  }
}

}  // namespace
}  // namespace heliotrope::environment

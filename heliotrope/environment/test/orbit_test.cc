#include "heliotrope/environment/orbit.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::environment {
namespace {

using testing::UniformReal;

OrbitParams Elements(double a_km, double e, double i, double raan, double w, double nu) {
  OrbitParams p;
  p.semi_major_axis_km = a_km;
  p.eccentricity = e;
  p.inclination_rad = i;
  p.raan_rad = raan;
  p.arg_periapsis_rad = w;
  p.true_anomaly_rad = nu;
  return p;
}

double Energy(const OrbitState& s, double mu) {
  return 0.5 * s.v_km_s.squaredNorm() - mu / s.r_km.norm();
}

double RelativeDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm() / b.norm();
}

TEST(SolveKeplerTest, SolvesKeplersEquationToTheLastBits) {
  for (double e : {0.0, 1e-9, 0.1, 0.5, 0.9, 0.95, 0.999}) {
    for (double M = -20.0; M <= 20.0; M += 0.0137) {
      const double E = SolveKepler(M, e);
      EXPECT_NEAR(E - e * std::sin(E), M, 4e-15 * std::max(1.0, std::abs(M))) << e << " " << M;
      EXPECT_LE(std::abs(E - M), e + 1e-15);
    }
  }
  EXPECT_EQ(SolveKepler(0.0, 0.9), 0.0);
  EXPECT_NEAR(SolveKepler(kPi, 0.9), kPi, 1e-15);
}

TEST(KeplerOrbitTest, CircularOrbitHasTheCircularSpeedAndRadius) {
  const KeplerOrbit orbit(Elements(1837.4, 0.0, DegToRad(90.0), 0.3, 0.0, 1.0), kMoonMuKm3S2);
  const double speed = std::sqrt(kMoonMuKm3S2 / 1837.4);
  for (double t = 0.0; t < 3.0 * orbit.period_s(); t += 97.0) {
    const OrbitState s = orbit.At(t);
    EXPECT_NEAR(s.r_km.norm(), 1837.4, 1e-10);
    EXPECT_NEAR(s.v_km_s.norm(), speed, 1e-13);
    EXPECT_NEAR(s.r_km.dot(s.v_km_s), 0.0, 1e-9);
  }
  // Luna-25's 100 km lunar orbit: 117.8 minutes.
  EXPECT_NEAR(orbit.period_s(), kTwoPi * std::sqrt(std::pow(1837.4, 3) / kMoonMuKm3S2), 1e-9);
  EXPECT_NEAR(orbit.period_s() / 60.0, 117.8, 0.05);
}

TEST(KeplerOrbitTest, StartsWhereTheElementsSay) {
  // Periapsis on +x, orbit in the xy plane (i = 0, RAAN = omega = 0).
  const double a = 7000.0, e = 0.3;
  const KeplerOrbit at_periapsis(Elements(a, e, 0.0, 0.0, 0.0, 0.0), kEarthMuKm3S2);
  const OrbitState p = at_periapsis.At(0.0);
  EXPECT_NEAR(RelativeDistance(p.r_km, Eigen::Vector3d(a * (1.0 - e), 0.0, 0.0)), 0.0, 1e-15);
  const double v_p = std::sqrt(kEarthMuKm3S2 / a * (1.0 + e) / (1.0 - e));  // vis-viva
  EXPECT_NEAR(RelativeDistance(p.v_km_s, Eigen::Vector3d(0.0, v_p, 0.0)), 0.0, 1e-15);
  // Half a period later: the apoapsis on -x.
  const OrbitState q = at_periapsis.At(0.5 * at_periapsis.period_s());
  EXPECT_NEAR(RelativeDistance(q.r_km, Eigen::Vector3d(-a * (1.0 + e), 0.0, 0.0)), 0.0, 1e-14);
  // i = 90 deg, RAAN = 90 deg, omega = 90 deg, nu = 0: the node on +y, the periapsis on +z.
  const KeplerOrbit polar(Elements(a, e, kHalfPi, kHalfPi, kHalfPi, 0.0), kEarthMuKm3S2);
  EXPECT_NEAR(RelativeDistance(polar.At(0.0).r_km, Eigen::Vector3d(0.0, 0.0, a * (1.0 - e))),
              0.0, 1e-15);
  // A true anomaly nu: r = a (1 - e²) / (1 + e cos nu) at the angle nu from the periapsis.
  const double nu = 2.0;
  const OrbitState s = KeplerOrbit(Elements(a, e, 0.0, 0.0, 0.0, nu), kEarthMuKm3S2).At(0.0);
  EXPECT_NEAR(s.r_km.norm(), a * (1.0 - e * e) / (1.0 + e * std::cos(nu)), 1e-9);
  EXPECT_NEAR(std::atan2(s.r_km.y(), s.r_km.x()), nu, 1e-14);
}

TEST(KeplerOrbitTest, VelocityIsTheDerivativeOfPosition) {
  const KeplerOrbit orbit(Elements(1837.4, 0.6, 1.1, 0.4, 2.0, 0.5), kMoonMuKm3S2);
  for (double t = 0.0; t < orbit.period_s(); t += 311.0) {
    const double h = 1e-2;
    const Eigen::Vector3d numeric = (orbit.At(t + h).r_km - orbit.At(t - h).r_km) / (2.0 * h);
    EXPECT_NEAR(RelativeDistance(numeric, orbit.At(t).v_km_s), 0.0, 1e-8) << t;
  }
}

TEST(KeplerOrbitTest, EdgeEccentricities) {
  for (double e : {0.0, 1e-12, 0.95}) {
    const KeplerOrbit orbit(Elements(40000.0, e, 0.5, 0.5, 0.5, 0.5), kEarthMuKm3S2);
    for (double t = -orbit.period_s(); t < orbit.period_s(); t += orbit.period_s() / 997.0) {
      const OrbitState s = orbit.At(t);
      ASSERT_TRUE(s.r_km.allFinite() && s.v_km_s.allFinite()) << e << " " << t;
      EXPECT_GE(s.r_km.norm(), 40000.0 * (1.0 - e) * (1.0 - 1e-14));
      EXPECT_LE(s.r_km.norm(), 40000.0 * (1.0 + e) * (1.0 + 1e-14));
    }
  }
}

TEST(KeplerOrbitTest, RejectsOrbitsThatAreNotElliptic) {
  EXPECT_THROW(KeplerOrbit(Elements(1837.4, 1.0, 0, 0, 0, 0), kMoonMuKm3S2), ParameterError);
  EXPECT_THROW(KeplerOrbit(Elements(1837.4, -0.1, 0, 0, 0, 0), kMoonMuKm3S2), ParameterError);
  EXPECT_THROW(KeplerOrbit(Elements(0.0, 0.1, 0, 0, 0, 0), kMoonMuKm3S2), ParameterError);
  EXPECT_THROW(KeplerOrbit(Elements(1837.4, 0.1, NAN, 0, 0, 0), kMoonMuKm3S2), ParameterError);
  try {
    KeplerOrbit(Elements(1837.4, 1.5, 0, 0, 0, 0), kMoonMuKm3S2);
    FAIL();
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.field(), "orbit.eccentricity");
    EXPECT_EQ(error.value(), "1.5");
  }
}

// Over all elements with e in [0, 0.95]: one period returns to the start, and the energy and
// the angular momentum stay at their closed forms -mu / 2a and sqrt(mu a (1 - e²)) over
// hundreds of orbits.
RC_GTEST_PROP(KeplerOrbitProperty, PeriodicAndConservative, ()) {
  const double e = *UniformReal(0.0, 0.95);
  const double a = *UniformReal(1800.0, 400000.0);
  const OrbitParams p = Elements(a, e, *UniformReal(0.0, kPi), *UniformReal(0.0, kTwoPi),
                                 *UniformReal(0.0, kTwoPi), *UniformReal(-kPi, kPi));
  const double mu = a < 6500.0 ? kMoonMuKm3S2 : kEarthMuKm3S2;
  const KeplerOrbit orbit(p, mu);
  const OrbitState start = orbit.At(0.0);
  const OrbitState back = orbit.At(orbit.period_s());
  RC_ASSERT(RelativeDistance(back.r_km, start.r_km) < 1e-9);
  RC_ASSERT(RelativeDistance(back.v_km_s, start.v_km_s) < 1e-9);
  const double energy = -mu / (2.0 * a);
  const double h = std::sqrt(mu * a * (1.0 - e * e));
  const Eigen::Vector3d h0_N = start.r_km.cross(start.v_km_s);
  const double t_step = orbit.period_s() * *UniformReal(0.3, 7.7);
  for (int k = 0; k < 60; ++k) {
    const OrbitState s = orbit.At(k * t_step);
    RC_ASSERT(std::abs(Energy(s, mu) / energy - 1.0) < 1e-12);
    const Eigen::Vector3d h_N = s.r_km.cross(s.v_km_s);
    RC_ASSERT(std::abs(h_N.norm() / h - 1.0) < 1e-12);
    RC_ASSERT(RelativeDistance(h_N, h0_N) < 1e-12);
  }
}

}  // namespace
}  // namespace heliotrope::environment

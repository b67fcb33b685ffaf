#include "heliotrope/environment/albedo.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <random>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/quadrature.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::environment {
namespace {

using sensor::Currents;
using sensor::PyramidSensor;

const PyramidSensor& Sensor() {
  static const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  return sensor;
}

// The defining integral taken independently of the library's rings and arcs: over the
// directions w from the spacecraft, in polar angles (θ, φ) around the nadir, each ray meeting
// the sphere at its near point, the cell's answer from sensor::MeasureCurrents itself, and
// adaptive Gauss–Kronrod in both angles (cut into many parts first so that no narrow sliver
// of a face's view falls between the first rule's points).
Currents DirectIntegral(const AlbedoView& view, double albedo) {
  const Eigen::Vector3d nadir = view.body_S;
  const Eigen::Vector3d e1 = nadir.unitOrthogonal(), e2 = nadir.cross(e1);
  const double k = view.sin_angular_radius, theta_m = std::asin(k);
  Currents out{};
  for (int n = 0; n < 4; ++n) {
    auto ring = [&](double theta) {
      const double st = std::sin(theta), ct = std::cos(theta);
      const double t = ct - std::sqrt(std::max(0.0, k * k - st * st));  // d = 1
      auto along = [&](double phi) {
        const Eigen::Vector3d w = ct * nadir + st * (std::cos(phi) * e1 + std::sin(phi) * e2);
        const double cos_i = (t * w - nadir).dot(view.sun_S) / k;  // (P − C) / R · s
        return cos_i > 0.0 ? cos_i * sensor::MeasureCurrents(Sensor(), w)[n] : 0.0;
      };
      return st * IntegrateAdaptive(along, 0.0, kTwoPi, 1e-11, 32);
    };
    out[n] = albedo / kPi * IntegrateAdaptive(ring, 0.0, theta_m, 1e-10, 8);
  }
  return out;
}

// ∫ cos i cos ε dΩ / π over a whole disc at zero phase (the Sun behind the spacecraft) for a
// cosine detector facing the body's centre, in closed form (x = cos γ):
//   2 k² ∫_k^1 x (1 − k x)(x − k) / (1 + k² − 2 k x)² dx
//     = (4k⁴ + 2k³ + 2k + (1 − k²)² ln((1 − k)/(1 + k))) / (8k),
// which tends to Lambert's (2/3) k² far away. A detector tilted by τ that still sees the whole
// disc gets cos τ times it (the tilt's other component integrates to zero by symmetry).
double FacingZeroPhase(double k) {
  return (4 * std::pow(k, 4) + 2 * std::pow(k, 3) + 2 * k +
          std::pow(1 - k * k, 2) * std::log((1 - k) / (1 + k))) / (8 * k);
}

TEST(ReflectedCurrentsTest, WholeDiscInViewMatchesTheClosedForm) {
  // The body on the boresight from 5,000 km above the Moon: the disc is 14.9° in radius, so
  // every direction in it is within α_M (K = 1) and within β + 14.9° = 82.7° < ε_PR of each
  // face's normal: each face is a bare cosine detector tilted by β from the nadir.
  const double rho = 0.12;
  const AlbedoView view = MakeAlbedoView(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                         kMoonRadiusKm, kMoonRadiusKm + 5000.0);
  const double want = rho * Sensor().cos_beta() * FacingZeroPhase(view.sin_angular_radius);
  const Currents fast = ReflectedCurrents(Sensor(), view, rho);
  const Currents reference = ReflectedCurrents(Sensor(), view, rho, kAlbedoReference);
  for (int n = 0; n < 4; ++n) {
    EXPECT_NEAR(fast[n], want, 1e-5 * want) << "face " << n + 1;
    EXPECT_NEAR(reference[n], want, 1e-12 * want) << "face " << n + 1;
  }
  // Far away the closed form is Lambert's (2/3) k², the law the next test checks.
  EXPECT_NEAR(FacingZeroPhase(1e-3), 2.0 / 3.0 * 1e-6, 1e-9);
}

TEST(ReflectedCurrentsTest, AFarBodyFollowsLambertsPhaseLaw) {
  // A sphere far away (k = 1e-4) reflects (2/3) ρ k² Φ(g) of the irradiance towards the
  // spacecraft, Φ(g) = (sin g + (π − g) cos g) / π at phase angle g; the cells answer to it as
  // to a star in its direction.
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d body(normal(random), normal(random), normal(random));
    const Eigen::Vector3d sun(normal(random), normal(random), normal(random));
    const AlbedoView view = MakeAlbedoView(body, sun, 1.0, 1e4);
    const double g = AngleBetween(view.sun_S, -view.body_S);
    const double phase = (std::sin(g) + (kPi - g) * std::cos(g)) / kPi;
    const Currents point = sensor::MeasureCurrents(Sensor(), view.body_S);
    const Currents got = ReflectedCurrents(Sensor(), view, 1.0, kAlbedoReference);
    for (int n = 0; n < 4; ++n) {
      const double want = 2.0 / 3.0 * 1e-8 * phase * point[n];
      // The cell's answer varies across the 0.01°-wide disc (and jumps at its cut-off).
      EXPECT_NEAR(got[n], want, 1e-3 * want + 1e-13) << trial << " face " << n + 1;
    }
  }
}

TEST(ReflectedCurrentsTest, NothingInViewGivesExactlyZero) {
  const double h = 100.0;
  // The body behind the sensor (its disc more than 90° from the boresight).
  auto behind = MakeAlbedoView(-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                               kMoonRadiusKm, kMoonRadiusKm + h);
  EXPECT_EQ(ReflectedCurrents(Sensor(), behind, 1.0), (Currents{0, 0, 0, 0}));
  // The night side: the Sun behind the body as seen from the spacecraft.
  auto night = MakeAlbedoView(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), kMoonRadiusKm,
                              kMoonRadiusKm + h);
  EXPECT_EQ(ReflectedCurrents(Sensor(), night, 1.0), (Currents{0, 0, 0, 0}));
  EXPECT_EQ(LitVisibleFraction(night), 0.0);
  // From 1,000 km the disc is 39.4° in radius. Centred on face 1's normal, it is 135.6° from
  // face 2's, beyond ε_PR + 39.4°: face 2 gets exactly 0, face 1 its fill.
  const Eigen::Vector3d n1 = Sensor().normals()[0], n2 = Sensor().normals()[1];
  auto lit = MakeAlbedoView(n1, -n1, kMoonRadiusKm, kMoonRadiusKm + 1000.0);
  const Currents c = ReflectedCurrents(Sensor(), lit, 1.0);
  ASSERT_GT(AngleBetween(n2, lit.body_S), Sensor().params().eps_pr + std::asin(lit.sin_angular_radius));
  EXPECT_EQ(c[1], 0.0);
  EXPECT_GT(c[0], 0.01);
}

TEST(ReflectedCurrentsTest, ReferenceQuadratureMatchesTheDirectIntegral) {
  // Geometries that cross every boundary: the terminator, the cut-off, the baffle's α_M and
  // the 90° limit within the disc, from 10 km to 10,000 km above the Moon.
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> log_height(1.0, 4.0);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Vector3d body(normal(random), normal(random), normal(random));
    const Eigen::Vector3d sun(normal(random), normal(random), normal(random));
    const double h = std::pow(10.0, log_height(random));
    const AlbedoView view = MakeAlbedoView(body, sun, kMoonRadiusKm, kMoonRadiusKm + h);
    const Currents want = DirectIntegral(view, 1.0);
    const Currents got = ReflectedCurrents(Sensor(), view, 1.0, kAlbedoReference);
    for (int n = 0; n < 4; ++n) {
      EXPECT_NEAR(got[n], want[n], 1e-7) << "trial " << trial << " face " << n + 1 << " h " << h;
    }
  }
}

// The default quadrature against the reference, over the whole space of geometries: within 1 %
// of the current or 1e-5 I_max, whichever is larger, at albedo 1 (the worst case: the error
// scales with ρ).
RC_GTEST_PROP(ReflectedCurrentsProperty, DefaultQuadratureIsWithinOnePercentOrTenMicro, ()) {
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, kPi);
  const double log_height = *testing::UniformReal(0.0, 5.0);  // 1 km to 100,000 km
  const AlbedoView view =
      MakeAlbedoView(body, sun, kMoonRadiusKm, kMoonRadiusKm + std::pow(10.0, log_height));
  const Currents fast = ReflectedCurrents(Sensor(), view, 1.0);
  const Currents reference = ReflectedCurrents(Sensor(), view, 1.0, kAlbedoReference);
  for (int n = 0; n < 4; ++n) {
    RC_ASSERT(std::isfinite(fast[n]) && fast[n] >= 0.0);
    RC_ASSERT(std::abs(fast[n] - reference[n]) <= std::max(0.01 * reference[n], 1e-5));
  }
}

// Where the default takes the body as a point (ρ k² ≤ kPointBodyMax: the Earth from the Moon,
// any body far enough), it is still within 1e-5 I_max of the reference integration.
RC_GTEST_PROP(ReflectedCurrentsProperty, APointBodyIsWithinTenMicroOfTheIntegral, ()) {
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, kPi);
  const double albedo = *testing::UniformReal(0.01, 1.0);
  // k from 1e-4 up to the largest the point form takes at this ρ.
  const double k_max = std::sqrt(kPointBodyMax / albedo);
  const double k = std::pow(10.0, *testing::UniformReal(-4.0, std::log10(k_max)));
  const AlbedoView view{body, sun, k};
  const Currents point = ReflectedCurrents(Sensor(), view, albedo);
  const Currents reference = ReflectedCurrents(Sensor(), view, albedo, kAlbedoReference);
  const Currents by_hand = PointBodyCurrents(Sensor(), view, albedo);
  for (int n = 0; n < 4; ++n) {
    RC_ASSERT(point[n] == by_hand[n]);
    RC_ASSERT(std::abs(point[n] - reference[n]) <= 1e-5);
  }
}

// A quarter turn about the boresight carries face 3 onto face 1, 1 onto 4, 4 onto 2, 2 onto 3.
RC_GTEST_PROP(ReflectedCurrentsProperty, AQuarterTurnAboutTheBoresightPermutesTheFaces, ()) {
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, kPi);
  const double h = std::pow(10.0, *testing::UniformReal(1.0, 4.0));
  const Eigen::Matrix3d quarter = Eigen::AngleAxisd(kHalfPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // The rings' azimuths start elsewhere in the turned geometry, so the two agree to the
  // quadrature's accuracy, not to the last bit.
  const Currents a = ReflectedCurrents(
      Sensor(), MakeAlbedoView(body, sun, kMoonRadiusKm, kMoonRadiusKm + h), 1.0, kAlbedoReference);
  const Currents b = ReflectedCurrents(
      Sensor(), MakeAlbedoView(quarter * body, quarter * sun, kMoonRadiusKm, kMoonRadiusKm + h), 1.0,
      kAlbedoReference);
  const double tolerance = 1e-7;
  RC_ASSERT(std::abs(b[0] - a[2]) <= tolerance);
  RC_ASSERT(std::abs(b[3] - a[0]) <= tolerance);
  RC_ASSERT(std::abs(b[1] - a[3]) <= tolerance);
  RC_ASSERT(std::abs(b[2] - a[1]) <= tolerance);
}

TEST(LitVisibleFractionTest, FullHalfAndNew) {
  const double h = 100.0;
  const Eigen::Vector3d nadir = -Eigen::Vector3d::UnitZ();
  auto at = [&](const Eigen::Vector3d& sun) {
    return LitVisibleFraction(MakeAlbedoView(nadir, sun, kMoonRadiusKm, kMoonRadiusKm + h));
  };
  EXPECT_NEAR(at(-nadir), 1.0, 1e-12);             // the Sun behind the spacecraft: full
  EXPECT_NEAR(at(Eigen::Vector3d::UnitX()), 0.5, 1e-9);  // the terminator through the nadir
  EXPECT_EQ(at(nadir), 0.0);                       // the Sun behind the body
  // Monotone in the Sun's angle from the zenith.
  double previous = 1.0;
  for (double deg = 0.0; deg <= 180.0; deg += 2.5) {
    const double f =
        at(std::cos(DegToRad(deg)) * -nadir + std::sin(DegToRad(deg)) * Eigen::Vector3d::UnitX());
    EXPECT_LE(f, previous + 1e-12) << deg;
    previous = f;
  }
}

TEST(MakeAlbedoViewTest, RefusesASpacecraftInsideTheBody) {
  EXPECT_THROW(MakeAlbedoView(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), 1737.4, 1737.4),
               ParameterError);
  EXPECT_THROW(MakeAlbedoView(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), 0.0, 10.0),
               ParameterError);
  EXPECT_THROW(MakeAlbedoView(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 1.0, 10.0),
               std::invalid_argument);
}

// A fully lit Sun: a geometry whose Sun is within 90° − γ_m of the zenith, any direction of it.
Eigen::Vector3d FullyLitSun(const Eigen::Vector3d& body, double k, double fraction,
                            double azimuth) {
  const Eigen::Vector3d zenith = -body.normalized();
  const Eigen::Vector3d e1 = zenith.unitOrthogonal(), e2 = zenith.cross(e1);
  const double psi = fraction * std::acos(std::sqrt(1.0 - k * k)) * 0.999;
  return std::cos(psi) * zenith + std::sin(psi) * (std::cos(azimuth) * e1 + std::sin(azimuth) * e2);
}

// The moments give the fully lit currents for every Sun: I_max (ρ/π) s · V_n is
// ReflectedCurrents to rounding (the same rings, the same arcs).
RC_GTEST_PROP(FullyLitMomentsProperty, DottedWithTheSunTheyAreTheCurrents, ()) {
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  const double k = kMoonRadiusKm / (kMoonRadiusKm + std::pow(10.0, *testing::UniformReal(0.5, 4.5)));
  const auto moments = FullyLitMoments(Sensor(), body, k);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Vector3d sun = FullyLitSun(body, k, *testing::UniformReal(0.0, 1.0),
                                            *testing::UniformReal(0.0, kTwoPi));
    const AlbedoView view{body, sun, k};
    RC_ASSERT(FullyLit(view));
    const Currents integrated = ReflectedCurrents(Sensor(), view, 1.0);
    for (int n = 0; n < 4; ++n) {
      const double from_moments = std::max(0.0, sun.dot(moments[n]) / kPi);
      RC_ASSERT(std::abs(from_moments - integrated[n]) <= 1e-12 + 1e-10 * integrated[n]);
    }
  }
}

// The Sun `offset_rad` from `sun`, turned about a random axis across it.
Eigen::Vector3d SunOffBy(const Eigen::Vector3d& sun, double offset_rad) {
  const Eigen::Vector3d across =
      Eigen::AngleAxisd(*testing::UniformReal(0.0, kTwoPi), sun) * sun.unitOrthogonal();
  return Eigen::AngleAxisd(offset_rad, across) * sun;
}

// The lit part's moments, dotted with their own Sun, are ReflectedCurrents to rounding; for a
// Sun up to 2° away they are within 1 % plus kSunOffsetErrorPerDeg2 ρ (offset in degrees)² of
// the reference integration for that Sun, from 50 km to 100,000 km above the Moon, at ρ = 1.
RC_GTEST_PROP(LitMomentsProperty, TheirSunsCurrentsAndANearSunsToSecondOrder, ()) {
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, kPi);
  const double k = kMoonRadiusKm / (kMoonRadiusKm + std::pow(10.0, *testing::UniformReal(1.7, 5.0)));
  const auto moments = LitMoments(Sensor(), body, k, sun);
  const Currents own = ReflectedCurrents(Sensor(), {body, sun, k}, 1.0);
  const double offset_deg = *testing::UniformReal(0.0, 2.0);
  const AlbedoView near{body, SunOffBy(sun, DegToRad(offset_deg)), k};
  const Currents reference = ReflectedCurrents(Sensor(), near, 1.0, kAlbedoReference);
  for (int n = 0; n < 4; ++n) {
    RC_ASSERT(std::abs(std::max(0.0, sun.dot(moments[n]) / kPi) - own[n]) <= 1e-12 + 1e-10 * own[n]);
    const double from_moments = std::max(0.0, near.sun_S.dot(moments[n]) / kPi);
    RC_ASSERT(std::abs(from_moments - reference[n]) <=
              std::max(0.01 * reference[n], 1e-5) + kSunOffsetErrorPerDeg2 * offset_deg * offset_deg);
  }
}

// With no lit point in view the currents are exactly 0 — the integration's and the reference's.
// (To 10⁶ km, where the Moon is a point body.)
RC_GTEST_PROP(NothingLitInViewProperty, MeansExactlyZero, ()) {
  const double k = kMoonRadiusKm / (kMoonRadiusKm + std::pow(10.0, *testing::UniformReal(1.0, 6.0)));
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  // Half the draws with the Sun near the body's direction, where its disc may hide it.
  const Eigen::Vector3d sun = *rc::gen::arbitrary<bool>()
                                  ? SunOffBy(body, *testing::UniformReal(0.0, 1.2 * std::asin(k)))
                                  : *testing::SunInBand(0.0, kPi);
  const AlbedoView view{body, sun, k};
  RC_CLASSIFY(NothingLitInView(view), "nothing lit in view");
  if (!NothingLitInView(view)) return;
  RC_ASSERT(ReflectedCurrents(Sensor(), view, 1.0) == (Currents{0.0, 0.0, 0.0, 0.0}));
  RC_ASSERT(ReflectedCurrents(Sensor(), view, 1.0, kAlbedoReference) == (Currents{0.0, 0.0, 0.0, 0.0}));
}

TEST(NothingLitInViewTest, TheSunBehindTheDiscOrTheDiscBehindTheSensor) {
  const double k = 0.5;  // the disc 30° in radius
  const Eigen::Vector3d ahead = Eigen::Vector3d::UnitX();
  auto at = [](double deg) { return Eigen::Vector3d(std::cos(DegToRad(deg)), std::sin(DegToRad(deg)), 0.0); };
  EXPECT_TRUE(NothingLitInView({ahead, at(29.9), k}));
  EXPECT_FALSE(NothingLitInView({ahead, at(30.1), k}));
  // The body 119.9° and 120.1° from the boresight: its near edge 89.9° and 90.1° from it.
  EXPECT_FALSE(NothingLitInView({at(119.9), at(-60.0), k}));
  EXPECT_TRUE(NothingLitInView({at(120.1), at(-60.0), k}));
  EXPECT_GT(ReflectedCurrents(Sensor(), {ahead, at(31.0), k}, 1.0)[2], 0.0);
}

TEST(FullyLitTest, TheLimbsCircleAgainstTheTerminator) {
  const double k = 0.5;  // γ_m = 60°: fully lit while the Sun is within 30° of the zenith
  const Eigen::Vector3d body = -Eigen::Vector3d::UnitZ();
  auto sun_at = [](double deg) {
    return Eigen::Vector3d(std::sin(DegToRad(deg)), 0.0, std::cos(DegToRad(deg)));
  };
  EXPECT_TRUE(FullyLit({body, sun_at(29.9), k}));
  EXPECT_FALSE(FullyLit({body, sun_at(30.1), k}));
  EXPECT_FALSE(FullyLit({body, sun_at(150.0), k}));
}

// The table, interpolated between 1° nodes, against the reference integration: within 1 % or
// 1e-5 I_max at ρ = kTableAlbedoMax (0.5), the largest it serves, from 10 km to 10,000 km
// above the Moon, any direction of the body, any fully lit Sun.
RC_GTEST_PROP(ReflectedLightTableProperty, WithinTheAccuracyOfTheIntegration, ()) {
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  const double k = kMoonRadiusKm / (kMoonRadiusKm + std::pow(10.0, *testing::UniformReal(1.0, 4.0)));
  const ReflectedLightTable table(Sensor(), k);
  const Eigen::Vector3d sun = FullyLitSun(body, k, *testing::UniformReal(0.0, 1.0),
                                          *testing::UniformReal(0.0, kTwoPi));
  const AlbedoView view{body, sun, k};
  const Currents looked_up = table.FullyLitCurrents(view, kTableAlbedoMax);
  const Currents reference = ReflectedCurrents(Sensor(), view, kTableAlbedoMax, kAlbedoReference);
  for (int n = 0; n < 4; ++n) {
    RC_ASSERT(std::isfinite(looked_up[n]) && looked_up[n] >= 0.0);
    RC_ASSERT(std::abs(looked_up[n] - reference[n]) <= std::max(0.01 * reference[n], 1e-5));
  }
  RC_ASSERT(table.nodes_integrated() > 0 && table.nodes_integrated() <= 16);
}

// The second grid serves a Sun within 1° of the boresight, lit to the terminator or fully: its
// currents are within 1 % or 1e-5 I_max, plus kSunOffsetErrorPerDeg2 ρ (the Sun's angle from
// the boresight in degrees)², of the reference integration at ρ = kTableAlbedoMax, from 54 km
// (R/d = kBoresightSunMaxSinRadius) to 10,000 km above the Moon, any direction of the body.
RC_GTEST_PROP(ReflectedLightTableProperty, ServesASunNearTheBoresight, ()) {
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  const double lowest_km = kMoonRadiusKm / kBoresightSunMaxSinRadius - kMoonRadiusKm;
  const double k = kMoonRadiusKm / (kMoonRadiusKm + std::pow(10.0, *testing::UniformReal(
                                                                       std::log10(lowest_km), 4.0)));
  const ReflectedLightTable table(Sensor(), k);
  const double offset_deg = *testing::UniformReal(0.0, RadToDeg(kBoresightSunMaxRad));
  const AlbedoView view{body, SunOffBy(Eigen::Vector3d::UnitX(), DegToRad(offset_deg)), k};
  const std::optional<Currents> looked_up = table.Currents(view, kTableAlbedoMax);
  RC_ASSERT(looked_up.has_value());
  const Currents reference = ReflectedCurrents(Sensor(), view, kTableAlbedoMax, kAlbedoReference);
  for (int n = 0; n < 4; ++n) {
    RC_ASSERT(std::isfinite((*looked_up)[n]) && (*looked_up)[n] >= 0.0);
    RC_ASSERT(std::abs((*looked_up)[n] - reference[n]) <=
              std::max(0.01 * reference[n], 1e-5) +
                  kSunOffsetErrorPerDeg2 * kTableAlbedoMax * offset_deg * offset_deg);
  }
  RC_CLASSIFY(FullyLit(view), "fully lit");
}

TEST(ReflectedLightTableTest, ServesOnlyWhatItsGridsHold) {
  const double k = kMoonRadiusKm / (kMoonRadiusKm + 100.0);
  const ReflectedLightTable table(Sensor(), k);
  const Eigen::Vector3d body = Eigen::Vector3d(0.1, 1.0, 0.2).normalized();  // the terminator in view
  auto off_boresight = [](double deg) {
    return Eigen::Vector3d(std::cos(DegToRad(deg)), 0.0, std::sin(DegToRad(deg)));
  };
  ASSERT_FALSE(FullyLit({body, off_boresight(0.0), k}));
  ASSERT_FALSE(NothingLitInView({body, off_boresight(0.0), k}));
  EXPECT_TRUE(table.Currents({body, off_boresight(0.99), k}, 0.12).has_value());
  EXPECT_FALSE(table.Currents({body, off_boresight(1.01), k}, 0.12).has_value());
  // Fully lit, any Sun: the first grid.
  const Eigen::Vector3d lit_sun = FullyLitSun(body, k, 0.5, 1.0);
  const std::optional<Currents> fully_lit = table.Currents({body, lit_sun, k}, 0.12);
  ASSERT_TRUE(fully_lit.has_value());
  EXPECT_EQ(*fully_lit, table.FullyLitCurrents({body, lit_sun, k}, 0.12));
  // Closer than kBoresightSunMaxSinRadius the second grid does not serve.
  const double close_k = 0.5 * (kBoresightSunMaxSinRadius + 1.0);
  const ReflectedLightTable close(Sensor(), close_k);
  ASSERT_FALSE(FullyLit({body, off_boresight(0.5), close_k}));
  EXPECT_FALSE(close.Currents({body, off_boresight(0.5), close_k}, 0.12).has_value());
}

// What reuse costs: after any geometry 50 km to 100,000 km above the Moon, and any move the
// cache may accept at 0.1° — the body's and the Sun's directions turned by up to 0.1° each
// about their own axes, or turned together by up to kCommonTurnAllowance × 0.1° with the angle
// between them changed by up to 0.1°; the angular radius changed by up to 0.1° — the cache's
// currents are within 1 % plus kReuseErrorPerDeg ρ × 0.1 of the integration, at ρ = 1.
RC_GTEST_PROP(ReflectedLightCacheProperty, ReuseWithinTheStatedError, ()) {
  const Eigen::Vector3d body = *testing::SunInBand(0.0, kPi);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, kPi);
  const double h = std::pow(10.0, *testing::UniformReal(std::log10(50.0), 5.0));
  const double update = DegToRad(0.1);
  const AlbedoView view = MakeAlbedoView(body, sun, kMoonRadiusKm, kMoonRadiusKm + h);
  auto turn = [&](double max_rad, const Eigen::Vector3d& axis) {
    return Eigen::AngleAxisd(*testing::UniformReal(-max_rad, max_rad), axis);
  };
  AlbedoView moved = view;
  if (*rc::gen::arbitrary<bool>()) {
    moved.body_S = turn(update, *testing::SunInBand(0.0, kPi)) * body;
    moved.sun_S = turn(update, *testing::SunInBand(0.0, kPi)) * sun;
  } else {
    const Eigen::Vector3d across = body.cross(sun);
    RC_PRE(across.norm() > 1e-3);
    const Eigen::AngleAxisd common = turn(kCommonTurnAllowance * update, *testing::SunInBand(0.0, kPi));
    moved.body_S = common * body;
    moved.sun_S = common * (turn(update, across.normalized()) * sun);
  }
  moved.sin_angular_radius =
      std::sin(std::asin(view.sin_angular_radius) + *testing::UniformReal(-update, update));
  RC_PRE(moved.sin_angular_radius < 1.0);
  ReflectedLightCache cache(update);
  cache.At(Sensor(), view, 1.0);
  const Currents reused = cache.At(Sensor(), moved, 1.0);
  const Currents exact = ReflectedCurrents(Sensor(), moved, 1.0);
  // Every such move is reused, but where the Sun crosses the body's direction (the plane of
  // the two turns over).
  const double apart = AngleBetween(body, sun);
  // (Views with no lit point in view are 0 without the cache.)
  if (apart > 2.0 * update && apart < kPi - 2.0 * update && !NothingLitInView(view) &&
      !NothingLitInView(moved)) {
    RC_ASSERT(cache.reuses() == 1);
  }
  for (int n = 0; n < 4; ++n) {
    RC_ASSERT(std::abs(reused[n] - exact[n]) <= 0.01 * exact[n] + kReuseErrorPerDeg * 0.1);
  }
}

// And the cache reuses nothing beyond its rule: after any geometry and any move of up to three
// times what it accepts, a reused view has its body within kCommonTurnAllowance × update of the
// integrated one, its Sun within one more update, and its angular radius within update.
RC_GTEST_PROP(ReflectedLightCacheProperty, ReusesOnlyWithinTheRule, ()) {
  const double update = DegToRad(0.1), reach = update * *testing::UniformReal(0.5, 3.0);
  const double k = kMoonRadiusKm / (kMoonRadiusKm + std::pow(10.0, *testing::UniformReal(1.7, 5.0)));
  const AlbedoView view{*testing::SunInBand(0.0, kPi), *testing::SunInBand(0.0, kPi), k};
  auto turn = [&](double max_rad) {
    return Eigen::AngleAxisd(*testing::UniformReal(-max_rad, max_rad), *testing::SunInBand(0.0, kPi));
  };
  const Eigen::AngleAxisd common = turn(kCommonTurnAllowance * reach);
  const AlbedoView moved{common * (turn(reach) * view.body_S), common * (turn(reach) * view.sun_S),
                         std::sin(std::asin(k) + *testing::UniformReal(-reach, reach))};
  ReflectedLightCache cache(update);
  cache.At(Sensor(), view, 0.12);
  cache.At(Sensor(), moved, 0.12);
  if (cache.reuses() == 1) {
    RC_ASSERT(AngleBetween(view.body_S, moved.body_S) <= kCommonTurnAllowance * update + 1e-12);
    RC_ASSERT(AngleBetween(view.sun_S, moved.sun_S) <= (kCommonTurnAllowance + 1.0) * update + 1e-12);
    RC_ASSERT(std::abs(std::asin(moved.sin_angular_radius) - std::asin(k)) <= update + 1e-12);
  }
  RC_CLASSIFY(cache.reuses() == 1, "reused");
}

// The table integrates the nodes of one eighth of the azimuths and takes the rest from the
// pyramid's symmetry: at every node its moments are as close to the reference integration's
// as the integration there is.
TEST(ReflectedLightTableTest, NodesFromTheSymmetryAreAsGoodAsTheIntegration) {
  const double k = kMoonRadiusKm / (kMoonRadiusKm + 100.0);
  const ReflectedLightTable table(Sensor(), k);
  const Eigen::Vector3d boresight = Eigen::Vector3d::UnitX();
  for (bool boresight_sun : {false, true}) {
    SCOPED_TRACE(boresight_sun ? "the boresight Sun's grid" : "the fully lit grid");
    double worst_integrated = 0.0, worst_looked_up = 0.0;
    // For the boresight Sun, bodies 72° to 108° from the boresight: the terminator in view
    // (nearer, the Sun is behind the disc; farther, the disc is fully lit).
    for (int i : boresight_sun ? std::array<int, 4>{73, 84, 97, 107} : std::array<int, 4>{1, 37, 90, 151}) {
      for (int j = 0; j < 360; j += 7) {
        const Eigen::Vector3d body = SunFromAngles(DegToRad(i), DegToRad(j));
        const auto looked_up = table.Moments(body, boresight_sun);
        const auto integrated = boresight_sun ? LitMoments(Sensor(), body, k, boresight)
                                              : FullyLitMoments(Sensor(), body, k);
        const auto reference =
            boresight_sun ? LitMoments(Sensor(), body, k, boresight, kAlbedoReference)
                          : FullyLitMoments(Sensor(), body, k, kAlbedoReference);
        for (int n = 0; n < 4; ++n) {
          const double scale = 1.0 + reference[n].norm();
          worst_integrated = std::max(worst_integrated, (integrated[n] - reference[n]).norm() / scale);
          worst_looked_up = std::max(worst_looked_up, (looked_up[n] - reference[n]).norm() / scale);
        }
      }
    }
    EXPECT_GT(worst_integrated, 0.0);
    EXPECT_LE(worst_looked_up, 1.5 * worst_integrated);
  }
  // Per grid, 4 polar angles, 4 × 4 nodes around each lookup, from 46 of the 360 azimuths at most.
  EXPECT_LE(table.nodes_integrated(), 2 * 4 * 4 * 46);
}

TEST(ReflectedLightTableTest, SharedByTheSameSensorAndSize) {
  const auto a = SharedReflectedLightTable(Sensor(), 0.9);
  const auto b = SharedReflectedLightTable(Sensor(), 0.9);
  const auto c = SharedReflectedLightTable(Sensor(), 0.8);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
  EXPECT_EQ(c->sin_angular_radius(), 0.8);
  EXPECT_THROW(ReflectedLightTable(Sensor(), 1.0), ParameterError);
}

// The cache integrates when the geometry has moved beyond its threshold and reuses the last
// computation within it; with a table it looks up the views the table serves (fully lit, or
// the Sun near the boresight) and integrates the rest.
TEST(ReflectedLightCacheTest, IntegratesOnlyWhenTheGeometryHasMoved) {
  const double k = kMoonRadiusKm / (kMoonRadiusKm + 100.0), update = DegToRad(0.1);
  const Eigen::Vector3d body = Eigen::Vector3d(-1.0, 0.3, 0.2).normalized();
  // The Sun near the horizon: the terminator in view, so the table does not serve.
  const Eigen::Vector3d sun = Eigen::Vector3d(0.2, 1.0, 0.1).normalized();
  const AlbedoView view{body, sun, k};
  ASSERT_FALSE(FullyLit(view));
  ReflectedLightCache cache(update);
  const Currents first = cache.At(Sensor(), view, 0.12);
  EXPECT_EQ(first, ReflectedCurrents(Sensor(), view, 0.12));
  // A common turn (the spacecraft rotating) is reused up to kCommonTurnAllowance × update.
  auto about_z = [](double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  const Eigen::Matrix3d small = about_z(0.5 * update), common = about_z((kCommonTurnAllowance - 0.5) * update);
  const Eigen::Matrix3d large = about_z((kCommonTurnAllowance + 0.5) * update);
  const AlbedoView near{small * body, small * sun, k};
  EXPECT_EQ(cache.At(Sensor(), near, 0.12), first);
  const AlbedoView turned{common * body, common * sun, k};
  EXPECT_EQ(cache.At(Sensor(), turned, 0.12), first);
  EXPECT_EQ(cache.integrations(), 1);
  // The Sun alone turned as far: the geometry has changed, and the cache integrates.
  const AlbedoView sun_turned{body, common * sun, k};
  EXPECT_EQ(cache.At(Sensor(), sun_turned, 0.12), ReflectedCurrents(Sensor(), sun_turned, 0.12));
  EXPECT_EQ(cache.integrations(), 2);
  cache.At(Sensor(), view, 0.12);
  EXPECT_EQ(cache.integrations(), 3);
  const AlbedoView far{large * body, large * sun, k};
  EXPECT_EQ(cache.At(Sensor(), far, 0.12), ReflectedCurrents(Sensor(), far, 0.12));
  EXPECT_EQ(cache.integrations(), 4);
  // The angular radius changed by more than update (R/d by 0.35 %, asin(R/d) by 0.59°).
  const AlbedoView farther{far.body_S, far.sun_S, k * (1.0 + 2.0 * update)};
  cache.At(Sensor(), farther, 0.12);
  EXPECT_EQ(cache.integrations(), 5);
  // No lit point in view: 0, without integrating, and the cache's last integration kept.
  const AlbedoView behind{Eigen::Vector3d(-1.0, 0.1, 0.0).normalized(), sun, k};
  ASSERT_TRUE(NothingLitInView(behind));
  EXPECT_EQ(cache.At(Sensor(), behind, 0.12), (Currents{0.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(cache.unlit(), 1);
  EXPECT_EQ(cache.integrations(), 5);
  EXPECT_EQ(cache.At(Sensor(), farther, 0.12), ReflectedCurrents(Sensor(), farther, 0.12));
  EXPECT_EQ(cache.integrations(), 5);
  // update 0: every new geometry integrates.
  ReflectedLightCache every(0.0);
  every.At(Sensor(), view, 0.12), every.At(Sensor(), near, 0.12);
  EXPECT_EQ(every.integrations(), 2);

  // With a table of this size, a fully lit view is looked up, and reused as an integration is.
  const auto table = std::make_shared<ReflectedLightTable>(Sensor(), k);
  ReflectedLightCache tabled(update, table);
  const AlbedoView lit{body, FullyLitSun(body, k, 0.5, 1.0), k};
  const Currents looked_up = tabled.At(Sensor(), lit, 0.12);
  EXPECT_EQ(tabled.At(Sensor(), {small * lit.body_S, small * lit.sun_S, k}, 0.12), looked_up);
  EXPECT_EQ(tabled.lookups(), 1);
  EXPECT_EQ(tabled.reuses(), 1);
  const AlbedoView lit_far{large * lit.body_S, large * lit.sun_S, k};
  ASSERT_TRUE(FullyLit(lit_far));
  tabled.At(Sensor(), lit_far, 0.12);
  EXPECT_EQ(tabled.lookups(), 2);
  EXPECT_EQ(tabled.integrations(), 0);
  const Currents integrated = ReflectedCurrents(Sensor(), lit, 0.12);
  for (int n = 0; n < 4; ++n) EXPECT_NEAR(looked_up[n], integrated[n], std::max(0.01 * integrated[n], 1e-5));
  // The terminator in view and the Sun within 1° of the boresight: the second grid.
  const AlbedoView near_boresight{Eigen::Vector3d(0.1, 1.0, 0.2).normalized(),
                                  Eigen::Vector3d(1.0, 0.01, 0.0).normalized(), k};
  ASSERT_FALSE(FullyLit(near_boresight));
  ASSERT_FALSE(NothingLitInView(near_boresight));
  EXPECT_EQ(tabled.At(Sensor(), near_boresight, 0.12), table->BoresightSunCurrents(near_boresight, 0.12));
  EXPECT_EQ(tabled.lookups(), 3);
  EXPECT_EQ(tabled.integrations(), 0);
  // Above kTableAlbedoMax, or at another size, it integrates.
  ReflectedLightCache bright(update, table), other_size(update, table);
  bright.At(Sensor(), lit, 0.9);
  ASSERT_TRUE(FullyLit({body, lit.sun_S, 1.01 * k}));
  other_size.At(Sensor(), {body, lit.sun_S, 1.01 * k}, 0.12);
  EXPECT_EQ(bright.integrations() + other_size.integrations(), 2);
  EXPECT_EQ(bright.lookups() + other_size.lookups(), 0);
}

}  // namespace
}  // namespace heliotrope::environment

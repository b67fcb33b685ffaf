#include "heliotrope/estimation/paper_estimator.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "heliotrope/math/angles.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::estimation {
namespace {

using sensor::Currents;
using sensor::MeasureCurrents;
using sensor::PyramidSensor;
using sensor::PyramidSensorParams;

// "Exact": within 1e-6° as atan2(|a×b|, a·b) measures it.
const double kExact = DegToRad(1e-6);

PyramidSensorParams Params(double beta_deg, double alpha_m_deg, double eps_pr_deg) {
  return {DegToRad(beta_deg), DegToRad(alpha_m_deg), DegToRad(eps_pr_deg), 1.0};
}

// Sensors for which the paper's claim applies: α_gr ≤ α_M (no shading below α_gr) and
// ε_PR ≥ arccos(cos α_gr cos β) (no single lit face below α_gr).
std::vector<PyramidSensorParams> ClaimSensors() {
  return {sensor::DefaultPyramidSensorParams(), Params(45.0, 50.0, 60.0), Params(55.0, 60.0, 80.0),
          Params(75.0, 75.0, 89.0), Params(30.0, 40.0, 90.0)};
}

RC_GTEST_PROP(PaperEstimatorProperty, ExactForEveryAzimuthUpToAlphaGr, ()) {
  const auto sensors = ClaimSensors();
  const auto& params = sensors[*rc::gen::inRange<std::size_t>(0, sensors.size())];
  const PyramidSensor sensor(params);
  RC_PRE(sensor::AlphaGr(params.beta) <= params.alpha_m);
  RC_PRE(params.eps_pr >= sensor::MinEpsPrWithoutSingleFace(params.beta));
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, sensor::AlphaGr(params.beta));
  const SunEstimate estimate = PaperEstimator(sensor).Estimate(MeasureCurrents(sensor, sun));
  RC_ASSERT(estimate.ok());
  RC_ASSERT(estimate.lit >= 2);
  RC_ASSERT(AngleBetween(estimate.sun_S, sun) <= kExact);
}

// At α_gr itself the two-face root is the square root of a discriminant that vanishes, so
// rounding of 1e-16 in the currents moves the direction by up to √1e-16 = 1e-8 rad: that
// is the conditioning of the data, not of the method. 6e-8 rad (3.4e-6°) bounds it.
constexpr double kAtAlphaGr = 6e-8;

TEST(PaperEstimatorTest, ExactAtAlphaGrOnTheDiagonal) {
  for (const PyramidSensorParams& params : ClaimSensors()) {
    const PyramidSensor sensor(params);
    const PaperEstimator estimator(sensor);
    const double alpha_gr = sensor::AlphaGr(params.beta);
    for (double phi_deg : {45.0, 135.0, 225.0, 315.0}) {
      const Eigen::Vector3d at = SunFromAngles(alpha_gr, DegToRad(phi_deg));
      const SunEstimate exact = estimator.Estimate(MeasureCurrents(sensor, at));
      EXPECT_LE(AngleBetween(exact.sun_S, at), kAtAlphaGr) << "beta " << RadToDeg(params.beta);
      const Eigen::Vector3d below = SunFromAngles(alpha_gr - DegToRad(1e-4), DegToRad(phi_deg));
      EXPECT_LE(AngleBetween(estimator.Estimate(MeasureCurrents(sensor, below)).sun_S, below),
                kExact);
    }
  }
}

TEST(PaperEstimatorTest, NotExactJustAboveAlphaGrOnTheDiagonal) {
  // α_gr is sharp where the two faces opposite the lit pair are dark at α_gr on the
  // diagonal: cos α_gr (2 cos²β − sin²β) / (2 cos β) ≤ cos ε_PR, true for every β ≥ arctan √2
  // (the default). For a flatter pyramid all four faces are still lit there, and exact.
  for (const PyramidSensorParams& params : ClaimSensors()) {
    const double cb = std::cos(params.beta), sb = std::sin(params.beta);
    const double alpha_gr = sensor::AlphaGr(params.beta);
    const bool sharp =
        std::cos(alpha_gr) * (2 * cb * cb - sb * sb) / (2 * cb) <= std::cos(params.eps_pr);
    const PyramidSensor sensor(params);
    const PaperEstimator estimator(sensor);
    for (double phi_deg : {45.0, 135.0, 225.0, 315.0}) {
      const Eigen::Vector3d above = SunFromAngles(alpha_gr + DegToRad(0.05), DegToRad(phi_deg));
      const SunEstimate estimate = estimator.Estimate(MeasureCurrents(sensor, above));
      if (sharp) {
        EXPECT_EQ(estimate.lit, 2);
        EXPECT_GT(AngleBetween(estimate.sun_S, above), DegToRad(0.01))
            << "beta " << RadToDeg(params.beta);
      } else {
        EXPECT_EQ(estimate.lit, 4);
        EXPECT_LE(AngleBetween(estimate.sun_S, above), kExact);
      }
    }
  }
}

RC_GTEST_PROP(PaperEstimatorProperty, ThreeLitFacesAreExactEverywhereShadedOrNot, ()) {
  const auto sensors = ClaimSensors();
  const PyramidSensor sensor(sensors[*rc::gen::inRange<std::size_t>(0, sensors.size())]);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, DegToRad(89.999));
  const SunEstimate estimate = PaperEstimator(sensor).Estimate(MeasureCurrents(sensor, sun));
  RC_PRE(estimate.lit == 3);
  RC_ASSERT(AngleBetween(estimate.sun_S, sun) <= kExact);
}

TEST(PaperEstimatorTest, ThreeLitFacesOccurInTheShadedBand) {
  // The property above must see shaded three-face cases: check that they exist.
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const Eigen::Vector3d sun = SunFromAngles(DegToRad(75.0), 0.0);  // aligned with face 3
  const Currents i = MeasureCurrents(sensor, sun);
  EXPECT_LT(sensor.IlluminationFromCosAlpha(sun.x()), 1.0);
  const SunEstimate estimate = PaperEstimator(sensor).Estimate(i);
  EXPECT_EQ(estimate.lit, 3);
  EXPECT_LE(AngleBetween(estimate.sun_S, sun), kExact);
}

RC_GTEST_PROP(PaperEstimatorProperty, RoundTripWhereExact, ()) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, DegToRad(89.9));
  const Currents measured = MeasureCurrents(sensor, sun);
  const SunEstimate estimate = PaperEstimator(sensor).Estimate(measured);
  RC_PRE(estimate.ok() && AngleBetween(estimate.sun_S, sun) <= kExact);
  const Currents again = MeasureCurrents(sensor, estimate.sun_S);
  for (int n = 0; n < 4; ++n) {
    // The same faces lit, and the same currents; near α_gr the direction itself is only
    // good to ~1e-8 rad (the vanishing discriminant), so the currents are too.
    RC_ASSERT((again[n] > 0.0) == (measured[n] > 0.0) ||
              std::abs(sun.dot(sensor.normals()[n]) - sensor.cos_eps_pr()) < 1e-7);
    RC_ASSERT(std::abs(again[n] - measured[n]) <= 1e-7);
  }
}

TEST(PaperEstimatorTest, RoundTripIsTightAwayFromAlphaGr) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator estimator(sensor);
  for (double alpha_deg : {0.0, 5.0, 20.0, 40.0, 55.0}) {
    for (double phi_deg = 0.0; phi_deg < 360.0; phi_deg += 7.5) {
      const Eigen::Vector3d sun = SunFromAngles(DegToRad(alpha_deg), DegToRad(phi_deg));
      const Currents measured = MeasureCurrents(sensor, sun);
      const SunEstimate estimate = estimator.Estimate(measured);
      EXPECT_LE(AngleBetween(estimate.sun_S, sun), 1e-13) << alpha_deg << " " << phi_deg;
      const Currents again = MeasureCurrents(sensor, estimate.sun_S);
      for (int n = 0; n < 4; ++n) EXPECT_NEAR(again[n], measured[n], 1e-14);
    }
  }
}

TEST(PaperEstimatorTest, SingleFaceUsesTheFaceAzimuthAndBetaPlusArccos) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator estimator(sensor);
  const double beta = sensor.params().beta;
  // Face 3 (+Y) alone at i = 0.3: α = β + arccos 0.3 ≥ 90° → 90°, φ = 0.
  SunEstimate e = estimator.Estimate({0.0, 0.0, 0.3, 0.0});
  EXPECT_EQ(e.lit, 1);
  EXPECT_NEAR(e.alpha(), std::min(kHalfPi, beta + std::acos(0.3)), 1e-15);
  EXPECT_NEAR(e.phi(), 0.0, 1e-15);
  // Face 1 (+Z) alone at i = 0.999: α = β + arccos 0.999 < 90°, φ = 90°.
  e = estimator.Estimate({0.999, 0.0, 0.0, 0.0});
  EXPECT_NEAR(e.alpha(), beta + std::acos(0.999), 1e-14);
  EXPECT_NEAR(e.phi(), kHalfPi, 1e-15);
  // Face 2 (−Z) and face 4 (−Y).
  EXPECT_NEAR(estimator.Estimate({0.0, 1.0, 0.0, 0.0}).phi(), 3.0 * kHalfPi, 1e-15);
  EXPECT_NEAR(estimator.Estimate({0.0, 0.0, 0.0, 1.0}).phi(), kPi, 1e-15);
  EXPECT_NEAR(estimator.Estimate({0.0, 0.0, 0.0, 1.0}).alpha(), beta, 1e-15);
}

TEST(PaperEstimatorTest, SingleFaceBelowAlphaGrNeedsSmallEpsPr) {
  // docs/specification.md §3: one lit face first appears on the aligned azimuth, where the side faces see
  // the Sun at cos ε = cos α cos β; below arccos(cos α_gr cos β) ≈ 79.1° it happens under α_gr.
  const PyramidSensor low(Params(RadToDeg(sensor::DefaultBeta()), 70.0, 75.0));
  const Eigen::Vector3d sun = SunFromAngles(DegToRad(59.0), 0.0);
  EXPECT_EQ(PaperEstimator(low).Estimate(MeasureCurrents(low, sun)).lit, 1);
  const PyramidSensor def(sensor::DefaultPyramidSensorParams());
  EXPECT_EQ(PaperEstimator(def).Estimate(MeasureCurrents(def, sun)).lit, 3);
}

TEST(PaperEstimatorTest, FourLitFacesUseLeastSquares) {
  // Inconsistent currents (noise): the direction of the least-squares solution of the four
  // equations n_n · v = i_n (K scales v only), solved here independently of the estimator's
  // closed form by Householder QR and by SVD of the 4×3 system of face normals.
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator estimator(sensor);
  const Currents cases[] = {
      {0.40, 0.36, 0.39, 0.35}, {0.52, 0.20, 0.31, 0.44}, {0.9, 0.1, 0.1, 0.1}};
  for (const Currents& i : cases) {
    Eigen::Matrix<double, 4, 3> normals;
    Eigen::Vector4d rhs;
    for (int n = 0; n < 4; ++n) {
      normals.row(n) = sensor.normals()[static_cast<std::size_t>(n)].transpose();
      rhs[n] = i[static_cast<std::size_t>(n)];
    }
    const Eigen::Vector3d qr = normals.colPivHouseholderQr().solve(rhs).normalized();
    const Eigen::Vector3d svd =
        normals.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(rhs).normalized();
    ASSERT_LE(AngleBetween(qr, svd), 1e-14);
    // The residual is orthogonal to the columns: the normal equations hold.
    const Eigen::Vector3d v = normals.colPivHouseholderQr().solve(rhs);
    ASSERT_LE((normals.transpose() * (normals * v - rhs)).norm(), 1e-14);
    const SunEstimate e = estimator.Estimate(i);
    EXPECT_EQ(e.lit, 4);
    EXPECT_LE(AngleBetween(e.sun_S, qr), 1e-14);
  }
}

TEST(PaperEstimatorTest, BadCurrentsGetTheirStatusAndFace) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator estimator(sensor);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    Currents currents;
    EstimateStatus status;
    int face;
  };
  const Case cases[] = {
      {{0.1, nan, 0.1, 0.1}, EstimateStatus::kNotFinite, 1},
      {{inf, 0.1, 0.1, 0.1}, EstimateStatus::kNotFinite, 0},
      {{0.1, 0.1, 0.1, -inf}, EstimateStatus::kNotFinite, 3},
      {{0.1, 0.1, -1e-9, 0.1}, EstimateStatus::kNegative, 2},
      {{0.1, 1.0 + 2e-6, 0.1, 0.1}, EstimateStatus::kOverRange, 1},
      {{0.0, 0.0, 0.0, 0.0}, EstimateStatus::kNoSun, -1},
      {{0.0, -0.0, 0.0, 0.0}, EstimateStatus::kNoSun, -1},
  };
  for (const Case& c : cases) {
    const SunEstimate e = estimator.Estimate(c.currents);
    EXPECT_EQ(e.status, c.status) << StatusName(e.status);
    EXPECT_EQ(e.bad_face, c.face);
    EXPECT_TRUE(e.sun_S.allFinite());
    EXPECT_NEAR(e.sun_S.norm(), 1.0, 1e-15);
    EXPECT_FALSE(DescribeStatus(e, c.currents, 1.0, kDefaultConsistencyTolerance).empty());
  }
  // Within the stated tolerance a current at I_max is accepted and treated as I_max.
  const SunEstimate at_limit = estimator.Estimate({0.0, 0.0, 1.0 + 5e-7, 0.0});
  EXPECT_TRUE(at_limit.ok());
  EXPECT_NEAR(at_limit.alpha(), sensor.params().beta, 1e-15);
}

RC_GTEST_PROP(PaperEstimatorProperty, AnyInputGivesAUnitVectorAndAConsistentStatus,
              (double a, double b, double c, double d)) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const Currents i{a, b, c, d};
  const SunEstimate e = PaperEstimator(sensor).Estimate(i);
  RC_ASSERT(e.sun_S.allFinite());
  RC_ASSERT(std::abs(e.sun_S.norm() - 1.0) <= 1e-15);
  RC_ASSERT(std::isfinite(e.alpha()) && std::isfinite(e.phi()));
  bool any_bad = false, any_lit = false;
  for (double x : i) {
    any_bad = any_bad || !std::isfinite(x) || x < 0.0 || x > 1.0 + kOverRangeTolerance;
    any_lit = any_lit || x > 0.0;
  }
  if (any_bad) {
    RC_ASSERT(!e.ok() && e.status != EstimateStatus::kNoSun);
  } else {
    RC_ASSERT(e.status == (any_lit ? EstimateStatus::kOk : EstimateStatus::kNoSun));
  }
}

RC_GTEST_PROP(PaperEstimatorProperty, InRangeCurrentsAlwaysEstimate, ()) {
  // Physically impossible but in-range readings (e.g. two opposite faces lit) still give
  // a unit vector, never NaN.
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  Currents i{};
  for (double& x : i) x = *rc::gen::oneOf(rc::gen::just(0.0), testing::UniformReal(0.0, 1.0));
  const SunEstimate e = PaperEstimator(sensor).Estimate(i);
  RC_ASSERT(e.sun_S.allFinite());
  RC_ASSERT(std::abs(e.sun_S.norm() - 1.0) <= 1e-15);
}

// --- The other readings of the rule (PaperRule) ---------------------------------------------

PaperEstimator WithRule(const PyramidSensor& sensor, TwoFaceRoot root, bool invert_shading) {
  return PaperEstimator(sensor, PaperRule{root, invert_shading});
}

TEST(PaperRuleTest, TheDefaultRuleIsTheSpecifiedOne) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator plain(sensor);
  const PaperEstimator explicit_rule = WithRule(sensor, TwoFaceRoot::kNearBoresight, false);
  EXPECT_EQ(plain.rule().root, TwoFaceRoot::kNearBoresight);
  EXPECT_FALSE(plain.rule().invert_shading);
  for (double alpha_deg = 0.0; alpha_deg < 90.0; alpha_deg += 0.7) {
    for (double phi_deg = 0.0; phi_deg < 360.0; phi_deg += 11.0) {
      const Currents i =
          MeasureCurrents(sensor, SunFromAngles(DegToRad(alpha_deg), DegToRad(phi_deg)));
      EXPECT_EQ(plain.Estimate(i).sun_S, explicit_rule.Estimate(i).sun_S);
    }
  }
}

// On the diagonal φ = 45° (faces 1 and 3 lit, 2 and 4 dark, for α above ~35°) the plane of
// the two lit normals n1 = (cos β, 0, sin β), n3 = (cos β, sin β, 0) contains their sum, whose
// off-boresight angle is arctan(√2 sin β / (2 cos β)) = arctan(tan β / √2) = α_gr. The true
// Sun crosses that plane at α_gr, so above it the Sun is the point of the two-face line on the
// far side (smaller X) and the near root is its mirror image, α_rec = 2 α_gr − α; with K = 1
// (α ≤ α_M) the far root is then the Sun itself, and below α_gr it is the mirror instead.
TEST(PaperRuleTest, FarRootIsExactOnTheDiagonalBetweenAlphaGrAndAlphaM) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator far = WithRule(sensor, TwoFaceRoot::kFarFromBoresight, false);
  const double alpha_gr = sensor::AlphaGr(sensor.params().beta);
  for (double phi_deg : {45.0, 135.0, 225.0, 315.0}) {
    for (double alpha = alpha_gr + DegToRad(0.01); alpha <= sensor.params().alpha_m;
         alpha += DegToRad(0.37)) {
      const Eigen::Vector3d sun = SunFromAngles(alpha, DegToRad(phi_deg));
      const SunEstimate e = far.Estimate(MeasureCurrents(sensor, sun));
      ASSERT_EQ(e.lit, 2);
      EXPECT_LE(AngleBetween(e.sun_S, sun), kExact) << RadToDeg(alpha);
    }
    // Below α_gr the far root is the mirror: α_rec = 2 α_gr − α.
    const double below = alpha_gr - DegToRad(5.0);
    const SunEstimate e =
        far.Estimate(MeasureCurrents(sensor, SunFromAngles(below, DegToRad(phi_deg))));
    EXPECT_NEAR(e.alpha(), 2.0 * alpha_gr - below, 1e-9);
  }
}

// Sweeps α outward at one azimuth, one reading per step with the state carried over; returns
// the largest angle error over the α in [from, to].
double SweepError(const PaperEstimator& estimator, const PyramidSensor& sensor, double phi_deg,
                  double from_deg, double to_deg) {
  EstimatorState state;
  double worst = 0.0;
  for (double alpha_deg = 30.0; alpha_deg <= to_deg + 1e-9; alpha_deg += 0.05) {
    const Eigen::Vector3d sun = SunFromAngles(DegToRad(alpha_deg), DegToRad(phi_deg));
    Reading reading;
    reading.currents = MeasureCurrents(sensor, sun);
    reading.dt_s = 0.05;
    const SunEstimate e = estimator.Update(reading, &state);
    EXPECT_TRUE(state.valid);
    EXPECT_EQ(state.sun_S, e.sun_S);
    if (alpha_deg >= from_deg) worst = std::max(worst, AngleBetween(e.sun_S, sun));
  }
  return worst;
}

// Continuity across the plane of the normals: there the two roots are p ± |t| d with t the
// Sun's signed distance along d, which passes through zero. One step before, the estimate is
// p + t₀ d (t₀ > 0); one step after, the Sun is at p − |t| d and the mirror at p + |t| d, and
// (t₀ − |t|)² < (t₀ + |t|)²: the mirror is the nearer. So on the diagonal, where two faces
// are lit on both sides of α_gr, the nearest-previous rule stays on the mirror branch,
// exactly as the near-boresight rule does.
TEST(PaperRuleTest, ContinuityStaysOnTheMirrorAcrossAlphaGrOnTheDiagonal) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator continuity = WithRule(sensor, TwoFaceRoot::kNearestPrevious, false);
  const double alpha_gr_deg = RadToDeg(sensor::AlphaGr(sensor.params().beta));
  EXPECT_LE(SweepError(continuity, sensor, 45.0, 30.0, alpha_gr_deg - 0.01), kExact);
  EstimatorState state;
  for (double alpha_deg = 30.0; alpha_deg <= 70.0 + 1e-9; alpha_deg += 0.05) {
    Reading reading;
    reading.currents = MeasureCurrents(sensor, SunFromAngles(DegToRad(alpha_deg), DegToRad(45.0)));
    const SunEstimate e = continuity.Update(reading, &state);
    if (alpha_deg > alpha_gr_deg + 0.01) {
      EXPECT_NEAR(e.alpha(), DegToRad(2.0 * alpha_gr_deg - alpha_deg), 1e-9) << alpha_deg;
    }
  }
  EXPECT_EQ(state.resets, 1);
}

// Where three faces are lit while the Sun crosses the plane of the two that stay lit, the
// three-face answer is exact, and when the third face goes dark the previous estimate is the
// Sun, past the plane: the nearest-previous rule takes the far root and follows it, exact up
// to α_M. At φ = 2° (default β and ε_PR): the plane is crossed at arctan(tan β / (√2 cos 43°))
// = 67.1°, face 2 goes dark at ≈ 71.9°; with α_M = 80° the near root is wrong from there on.
TEST(PaperRuleTest, ContinuityFollowsTheTrueRootFromThreeFacesNearAFaceAzimuth) {
  PyramidSensorParams params = sensor::DefaultPyramidSensorParams();
  params.alpha_m = DegToRad(80.0);
  const PyramidSensor sensor(params);
  const PaperEstimator continuity = WithRule(sensor, TwoFaceRoot::kNearestPrevious, false);
  const PaperEstimator near(sensor);
  const Eigen::Vector3d at75 = SunFromAngles(DegToRad(75.0), DegToRad(2.0));
  ASSERT_EQ(near.Estimate(MeasureCurrents(sensor, at75)).lit, 2);
  EXPECT_GT(AngleBetween(near.Estimate(MeasureCurrents(sensor, at75)).sun_S, at75), DegToRad(1.0));
  EXPECT_LE(SweepError(continuity, sensor, 2.0, 30.0, 80.0), kExact);
  // Without a previous estimate (Estimate) it is the near root.
  EXPECT_EQ(continuity.Estimate(MeasureCurrents(sensor, at75)).sun_S,
            near.Estimate(MeasureCurrents(sensor, at75)).sun_S);
}

TEST(PaperRuleTest, ContinuityRestartsAfterTheSunIsLost) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator continuity = WithRule(sensor, TwoFaceRoot::kNearestPrevious, false);
  EstimatorState state;
  Reading reading;
  reading.currents = MeasureCurrents(sensor, SunFromAngles(DegToRad(20.0), 0.3));
  continuity.Update(reading, &state);
  EXPECT_TRUE(state.valid);
  reading.currents = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(continuity.Update(reading, &state).status, EstimateStatus::kNoSun);
  EXPECT_FALSE(state.valid);
  reading.currents = MeasureCurrents(sensor, SunFromAngles(DegToRad(20.0), 0.3));
  continuity.Update(reading, &state);
  EXPECT_TRUE(state.valid);
  EXPECT_EQ(state.resets, 2);
  // The stateless rules leave the state alone.
  EstimatorState untouched;
  PaperEstimator(sensor).Update(reading, &untouched);
  EXPECT_FALSE(untouched.valid);
  EXPECT_EQ(untouched.resets, 0);
}

// Inverting K with the far root solves the full model, K included, for a Sun past the plane
// of the normals: the Sun itself is a fixed point of s = Solve(g / K(s)). Plain iteration
// does not reach it (it repels; the iteration cycles), the bisection on K does: exact on the
// diagonal from α_gr up to 89° for both the far and, past its crossing, continuity rules.
TEST(PaperRuleTest, InvertingKWithTheFarRootIsExactOnTheDiagonalAboveAlphaM) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator far = WithRule(sensor, TwoFaceRoot::kFarFromBoresight, true);
  const PaperEstimator far_plain = WithRule(sensor, TwoFaceRoot::kFarFromBoresight, false);
  for (double alpha_deg = 60.5; alpha_deg < 89.0; alpha_deg += 0.29) {
    const Eigen::Vector3d sun = SunFromAngles(DegToRad(alpha_deg), DegToRad(45.0));
    const Currents i = MeasureCurrents(sensor, sun);
    EXPECT_LE(AngleBetween(far.Estimate(i).sun_S, sun), 1e-9) << alpha_deg;
    if (alpha_deg > 70.5) {
      EXPECT_GT(AngleBetween(far_plain.Estimate(i).sun_S, sun), DegToRad(1.0));
    }
  }
  // With the near root the estimate is below α_M (K = 1) for α_M < α on the diagonal: no change.
  const PaperEstimator near = WithRule(sensor, TwoFaceRoot::kNearBoresight, true);
  for (double alpha_deg = 60.5; alpha_deg < 78.0; alpha_deg += 0.29) {
    const Currents i = MeasureCurrents(sensor, SunFromAngles(DegToRad(alpha_deg), DegToRad(45.0)));
    EXPECT_EQ(near.Estimate(i).sun_S, PaperEstimator(sensor).Estimate(i).sun_S) << alpha_deg;
  }
}

TEST(PaperRuleTest, InvertingKWithContinuityIsExactAboveAlphaMNearAFaceAzimuth) {
  PyramidSensorParams params = sensor::DefaultPyramidSensorParams();
  params.alpha_m = DegToRad(72.0);
  const PyramidSensor sensor(params);
  const PaperEstimator continuity = WithRule(sensor, TwoFaceRoot::kNearestPrevious, true);
  EXPECT_LE(SweepError(continuity, sensor, 2.0, 30.0, 80.0), 1e-9);
}

// The root that agrees with the dark faces: near a face azimuth, just past the plane of the two
// lit normals, the near root (the mirror, nearer the boresight) would light a third face that
// reads dark, and the far root is the Sun. On the diagonal both roots leave faces 2 and 4 dark
// (the mirror at 2 α_gr − α ≥ 50° for α ≤ 70°), so the rule cannot choose and keeps the near root.
TEST(PaperRuleTest, TheRootAgreeingWithTheDarkFaces) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator agreeing = WithRule(sensor, TwoFaceRoot::kConsistentWithDarkFaces, false);
  const PaperEstimator near(sensor);
  for (double phi_deg : {4.4, 85.6, 184.4, 355.6}) {
    const Eigen::Vector3d sun = SunFromAngles(DegToRad(66.5), DegToRad(phi_deg));
    const Currents i = MeasureCurrents(sensor, sun);
    ASSERT_EQ(near.Estimate(i).lit, 2);
    EXPECT_GT(AngleBetween(near.Estimate(i).sun_S, sun), DegToRad(0.1));
    EXPECT_LE(AngleBetween(agreeing.Estimate(i).sun_S, sun), kExact) << phi_deg;
  }
  for (double alpha_deg = 60.5; alpha_deg <= 70.0; alpha_deg += 0.5) {
    const Currents i = MeasureCurrents(sensor, SunFromAngles(DegToRad(alpha_deg), DegToRad(45.0)));
    EXPECT_EQ(agreeing.Estimate(i).sun_S, near.Estimate(i).sun_S) << alpha_deg;
  }
}

RC_GTEST_PROP(PaperRuleProperty, EveryRuleGivesAUnitVectorForAnyInput,
              (double a, double b, double c, double d)) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const auto root =
      *rc::gen::element(TwoFaceRoot::kNearBoresight, TwoFaceRoot::kFarFromBoresight,
                        TwoFaceRoot::kNearestPrevious, TwoFaceRoot::kConsistentWithDarkFaces);
  const PaperEstimator estimator = WithRule(sensor, root, *rc::gen::arbitrary<bool>());
  const auto in_range = rc::gen::oneOf(rc::gen::just(0.0), testing::UniformReal(0.0, 1.0));
  const bool physical = *rc::gen::arbitrary<bool>();
  const Currents i =
      physical ? Currents{*in_range, *in_range, *in_range, *in_range} : Currents{a, b, c, d};
  EstimatorState state;
  state.valid = *rc::gen::arbitrary<bool>();
  state.sun_S = *testing::SunInBand(0.0, DegToRad(90.0));
  Reading reading;
  reading.currents = i;
  for (const SunEstimate& e : {estimator.Estimate(i), estimator.Update(reading, &state)}) {
    RC_ASSERT(e.sun_S.allFinite());
    RC_ASSERT(std::abs(e.sun_S.norm() - 1.0) <= 1e-15);
  }
  RC_ASSERT(state.sun_S.allFinite());
}

}  // namespace
}  // namespace heliotrope::estimation

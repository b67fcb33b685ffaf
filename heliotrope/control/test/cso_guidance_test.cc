#include "heliotrope/control/cso_guidance.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/rotation.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::control {
namespace {

const Eigen::Vector3d kTarget(0.0, 0.0, -1.0);

TEST(CsoGuidanceTest, DefaultMountingIsEquationSeven) {
  const Eigen::Matrix3d r = DefaultMounting();
  EXPECT_TRUE(IsProperRotation(r));
  EXPECT_EQ(r * Eigen::Vector3d::UnitX(), kTarget);  // the boresight is body −Z
}

TEST(CsoGuidanceTest, EquationsElevenToThirteen) {
  const Eigen::Vector3d meas = Eigen::Vector3d(1.0, 0.0, -1.0).normalized();  // 45° off target
  const CsoError e = ComputeCsoError(meas, kTarget);
  EXPECT_NEAR(e.alpha_c, DegToRad(45.0), 1e-15);
  const Eigen::Vector3d axis = meas.cross(kTarget).normalized();  // eq. (11)
  EXPECT_NEAR(e.q_c.w(), std::cos(DegToRad(22.5)), 1e-15);
  EXPECT_TRUE(e.q_c.vec().isApprox(axis * std::sin(DegToRad(22.5)), 1e-15));
  EXPECT_TRUE(e.sigma.isApprox(axis * std::tan(DegToRad(45.0) / 4.0), 1e-14));
  // q_c maps body coordinates to those of the target attitude (as q_NB maps B to N): it
  // takes e_meas onto e_target, so σ(q_c) is the body's attitude error.
  EXPECT_TRUE((e.q_c * meas).isApprox(kTarget, 1e-15));
}

TEST(CsoGuidanceTest, ExactAtZeroAndDefinedAtOneEighty) {
  const CsoError zero = ComputeCsoError(kTarget, kTarget);
  EXPECT_EQ(zero.alpha_c, 0.0);
  EXPECT_EQ(zero.sigma, Eigen::Vector3d::Zero());
  const CsoError back = ComputeCsoError(-kTarget, kTarget);
  EXPECT_NEAR(back.alpha_c, kPi, 1e-7);
  EXPECT_TRUE(back.sigma.allFinite());
}

RC_GTEST_PROP(CsoGuidanceProperty, TurningAgainstSigmaReducesTheAngle, ()) {
  // Rotating the body by a small angle about −σ (what τ = −K_p σ does) brings the Sun closer
  // to the target: the sign convention of eq. (13) as our law uses it.
  const Eigen::Vector3d meas = *testing::SunInBand(DegToRad(1.0), DegToRad(90.0));
  // meas is drawn about +X; map it to be about the target instead.
  const Eigen::Quaterniond to_target =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), kTarget);
  const Eigen::Vector3d sun_B = to_target * meas;
  const CsoError err = ComputeCsoError(sun_B, kTarget);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(1e-3, -err.sigma.normalized()));
  const Eigen::Vector3d after =
      turn.conjugate() * sun_B;  // the fixed Sun seen from the turned body
  RC_ASSERT(AngleBetween(after, kTarget) < AngleBetween(sun_B, kTarget));
}

TEST(CsoGuidanceTest, GuardKeepsExactEstimatesAndReplacesInconsistentOnes) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::PaperEstimator estimator(sensor);
  // Below α_gr the estimate is exact and kept as it is.
  const Eigen::Vector3d good = SunFromAngles(DegToRad(50.0), DegToRad(45.0));
  const sensor::Currents ig = sensor::MeasureCurrents(sensor, good);
  const GuidanceVector kept = SelectGuidanceVector(sensor, ig, estimator.Estimate(ig), 1e-3);
  EXPECT_TRUE(kept.consistent);
  EXPECT_LT(AngleBetween(kept.sun_S, good), 1e-12);
  // The mirror ambiguity just above α_gr reproduces all readings: kept, too.
  const Eigen::Vector3d mirror = SunFromAngles(DegToRad(65.0), DegToRad(45.0));
  const sensor::Currents im = sensor::MeasureCurrents(sensor, mirror);
  EXPECT_TRUE(SelectGuidanceVector(sensor, im, estimator.Estimate(im), 1e-3).consistent);
  // The test turn's start (85°, 30°): the estimate lies across the boresight (φ ≈ 239°) and
  // is replaced by a vector in the lit faces' quadrant.
  const Eigen::Vector3d edge = SunFromAngles(DegToRad(85.0), DegToRad(30.0));
  const sensor::Currents ie = sensor::MeasureCurrents(sensor, edge);
  const estimation::SunEstimate bad = estimator.Estimate(ie);
  EXPECT_GT(std::abs(WrapPi(bad.phi() - DegToRad(30.0))), DegToRad(90.0));
  const GuidanceVector guard = SelectGuidanceVector(sensor, ie, bad, 1e-3);
  EXPECT_FALSE(guard.consistent);
  EXPECT_GT(RadToDeg(Azimuth(guard.sun_S)), 0.0);
  EXPECT_LT(RadToDeg(Azimuth(guard.sun_S)), 90.0);
  EXPECT_NEAR(guard.sun_S.norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace heliotrope::control

#include "heliotrope/control/cso_guidance.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "heliotrope/math/angles.h"
#include "heliotrope/math/rotation.h"
#include "heliotrope/sensor/sensor_mount.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::control {
namespace {

const Eigen::Vector3d kTarget(0.0, 0.0, -1.0);

TEST(CsoGuidanceTest, DefaultMountingIsEquationSeven) {
  const Eigen::Matrix3d r = sensor::DefaultMounting();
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

}  // namespace
}  // namespace heliotrope::control

// The rotation helpers against independent truth: the quaternion rate against the finite
// difference of a rotation whose motion is known in closed form, the MRPs against
// tan(θ/4) times the axis, a round trip through an MRP-to-quaternion map written out here,
// and the shadow set.

#include "heliotrope/math/rotation.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"

namespace heliotrope {
namespace {

// Equal as attitudes: q and −q are the same rotation.
bool IsNearQuaternion(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double tol) {
  return (a.coeffs() - b.coeffs()).norm() <= tol || (a.coeffs() + b.coeffs()).norm() <= tol;
}

// The quaternion of MRPs σ: (q_0, q_v) = ((1 − |σ|²), 2σ) / (1 + |σ|²).
Eigen::Quaterniond QuaternionFromMrp(const Eigen::Vector3d& sigma) {
  const double s2 = sigma.squaredNorm();
  const Eigen::Vector3d v = 2.0 * sigma / (1.0 + s2);
  return {(1.0 - s2) / (1.0 + s2), v.x(), v.y(), v.z()};
}

TEST(QuaternionRateTest, MatchesTheFiniteDifferenceOfAConstantBodyRateRotation) {
  // With a constant body rate ω_B the attitude is q(t) = q0 ⊗ exp(ω_B t / 2) (the rotation
  // of angle |ω| t about ω, applied in the body frame): the derivative at t = 0 by central
  // difference, O(h²) = 1e-12.
  Rng rng(7);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Quaterniond q0 = rng.UniformRotation();
    const Eigen::Vector3d w_B = rng.Normal3() * 0.3;
    const auto at = [&](double t) {
      return q0 * Eigen::Quaterniond(Eigen::AngleAxisd(w_B.norm() * t, w_B.normalized()));
    };
    const double h = 1e-5;
    const Eigen::Vector4d fd = (at(h).coeffs() - at(-h).coeffs()) / (2.0 * h);
    const Eigen::Vector4d rate = QuaternionRate(q0, w_B);
    EXPECT_LE((rate - fd).norm(), 1e-9) << rate.transpose() << " vs " << fd.transpose();
    // A rate in N would be ω_N = R ω_B on the left: not what the helper is.
    const Eigen::Vector3d w_N = q0 * w_B;
    const Eigen::Vector4d left =
        0.5 * (Eigen::Quaterniond(0.0, w_B.x(), w_B.y(), w_B.z()) * q0).coeffs();
    if ((w_N - w_B).norm() > 1e-3) {
      EXPECT_GT((left - fd).norm(), 1e-6);
    }
  }
}

TEST(QuaternionRateTest, AboutTheBodyZAxisFromIdentity) {
  // q(t) = (cos(ωt/2), 0, 0, sin(ωt/2)): q̇(0) = (0, 0, ω/2, 0) in (x, y, z, w) order.
  const Eigen::Vector4d rate = QuaternionRate(Eigen::Quaterniond::Identity(), {0.0, 0.0, 0.4});
  EXPECT_EQ(rate, Eigen::Vector4d(0.0, 0.0, 0.2, 0.0));
}

RC_GTEST_PROP(QuaternionRateProperty, KeepsTheNormConstant, ()) {
  // d|q|²/dt = 2 q · q̇ = 0 for a unit quaternion and any rate.
  Rng rng(*rc::gen::arbitrary<std::uint64_t>());
  const Eigen::Quaterniond q = rng.UniformRotation();
  const Eigen::Vector3d w = rng.Normal3();
  RC_ASSERT(std::abs(q.coeffs().dot(QuaternionRate(q, w))) <= 1e-14 * (1.0 + w.norm()));
}

TEST(MrpTest, IsTanQuarterAngleTimesTheAxis) {
  for (double theta_deg : {1e-3, 1.0, 30.0, 90.0, 179.0, 180.0}) {
    const double theta = DegToRad(theta_deg);
    const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
    const Eigen::Vector3d sigma = Mrp(Eigen::Quaterniond(Eigen::AngleAxisd(theta, axis)));
    EXPECT_NEAR(sigma.norm(), std::tan(theta / 4.0), 1e-15) << theta_deg;
    EXPECT_LE((sigma - std::tan(theta / 4.0) * axis).norm(), 1e-15) << theta_deg;
  }
}

TEST(MrpTest, SignConventionIsRightHanded) {
  // A positive turn about +z (x towards y) has σ_z > 0; about −z, σ_z < 0.
  const Eigen::Vector3d plus =
      Mrp(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  EXPECT_GT(plus.z(), 0.0);
  EXPECT_EQ(plus.x(), 0.0);
  EXPECT_EQ(plus.y(), 0.0);
  const Eigen::Vector3d minus =
      Mrp(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, -Eigen::Vector3d::UnitZ())));
  EXPECT_LT(minus.z(), 0.0);
  EXPECT_EQ(Mrp(Eigen::Quaterniond::Identity()), Eigen::Vector3d::Zero());
}

TEST(MrpTest, SmallAngleIsAQuarterOfTheRotationVector) {
  // σ = tan(θ/4) e = (θ/4) e (1 + θ²/48 + …).
  for (double theta : {1e-8, 1e-5, 1e-3, 1e-2}) {
    const Eigen::Vector3d e = Eigen::Vector3d(0.3, 0.4, -0.866).normalized();
    const Eigen::Vector3d sigma = Mrp(Eigen::Quaterniond(Eigen::AngleAxisd(theta, e)));
    EXPECT_LE((sigma - 0.25 * theta * e).norm(), 0.25 * theta * (theta * theta / 40.0) + 1e-22)
        << theta;
  }
}

RC_GTEST_PROP(MrpProperty, RoundTripThroughTheQuaternion, ()) {
  Rng rng(*rc::gen::arbitrary<std::uint64_t>());
  const Eigen::Quaterniond q = rng.UniformRotation();
  const Eigen::Vector3d sigma = Mrp(q);
  RC_ASSERT(sigma.norm() <= 1.0 + 1e-15);  // the shorter rotation
  RC_ASSERT(IsNearQuaternion(QuaternionFromMrp(sigma), q, 1e-14));
  RC_ASSERT((Mrp(QuaternionFromMrp(sigma)) - sigma).norm() <= 1e-14 * (1.0 + sigma.norm()));
}

RC_GTEST_PROP(MrpProperty, BothSignsOfTheQuaternionGiveTheSameMrp, ()) {
  Rng rng(*rc::gen::arbitrary<std::uint64_t>());
  const Eigen::Quaterniond q = rng.UniformRotation();
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  RC_ASSERT((Mrp(q) - Mrp(minus_q)).norm() <= 1e-15);
}

RC_GTEST_PROP(MrpProperty, TheLongRotationMapsToItsShadow, ()) {
  // For q_0 < 0 the raw σ = q_v / (1 + q_0) lies outside the unit ball; the same attitude's
  // shadow set σ_s = −σ / |σ|² is inside it, and is what Mrp returns.
  Rng rng(*rc::gen::arbitrary<std::uint64_t>());
  Eigen::Quaterniond q = rng.UniformRotation();
  if (q.w() > 0.0) q.coeffs() = -q.coeffs();
  RC_PRE(q.w() < -1e-3);
  const Eigen::Vector3d raw = q.vec() / (1.0 + q.w());
  RC_ASSERT(raw.norm() >= 1.0);
  const Eigen::Vector3d shadow = -raw / raw.squaredNorm();
  RC_ASSERT((Mrp(q) - shadow).norm() <= 1e-13 * (1.0 + shadow.norm()));
  // Both describe the same attitude.
  RC_ASSERT(IsNearQuaternion(QuaternionFromMrp(raw), QuaternionFromMrp(shadow), 1e-12));
}

TEST(MrpTest, HalfTurnHasUnitNorm) {
  // θ = π: |σ| = tan(π/4) = 1, on the boundary between a set and its shadow.
  const Eigen::Vector3d sigma = Mrp(Eigen::Quaterniond(0.0, 0.0, 1.0, 0.0));
  EXPECT_NEAR(sigma.norm(), 1.0, 1e-15);
  EXPECT_TRUE(sigma.allFinite());
}

TEST(IsProperRotationTest, TellsRotationsFromReflectionsAndScalings) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  EXPECT_TRUE(IsProperRotation(r));
  EXPECT_FALSE(IsProperRotation(-r));         // det −1
  EXPECT_FALSE(IsProperRotation(1.001 * r));  // not orthonormal
  Eigen::Matrix3d nan = r;
  nan(1, 2) = std::nan("");
  EXPECT_FALSE(IsProperRotation(nan));
  EXPECT_TRUE(IsProperRotation(1.0000001 * r, 1e-3));  // within a looser tolerance
}

}  // namespace
}  // namespace heliotrope

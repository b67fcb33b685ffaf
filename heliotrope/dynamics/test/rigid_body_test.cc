#include "heliotrope/dynamics/rigid_body.h"

#include <gtest/gtest.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::dynamics {
namespace {

// The longest run (docs/specification.md §5's time limit) at the default step.
constexpr double kStep = 0.1;
constexpr int kSteps = 36000;

TEST(RigidBodyTest, TorqueFreeConservesEnergyAndInertialMomentum) {
  Eigen::Matrix3d j;  // a full tensor, principal axes off the body axes
  j << 700, 12, -8, 12, 650, 15, -8, 15, 550;
  const RigidBody body(j);
  BodyState x;
  x.q_NB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  x.w_NB_B = Eigen::Vector3d(DegToRad(1.0), DegToRad(-1.0), DegToRad(1.0));
  const double e0 = body.KineticEnergy(x);
  const Eigen::Vector3d h0 = body.AngularMomentumN(x);
  for (int k = 0; k < kSteps; ++k) x = Rk4Step(body, x, Eigen::Vector3d::Zero(), kStep);
  EXPECT_LT(std::abs(body.KineticEnergy(x) - e0) / e0, 1e-9);
  EXPECT_LT((body.AngularMomentumN(x) - h0).norm() / h0.norm(), 1e-9);
  EXPECT_NEAR(x.q_NB.norm(), 1.0, 1e-15);
}

TEST(RigidBodyTest, AxisymmetricBodyPrecessesInClosedForm) {
  // J = diag(I, I, I3): ω_z is constant and (ω_x, ω_y) turns at Ω = (I3 − I) ω_z / I.
  const double i = 600.0, i3 = 450.0;
  const RigidBody body(Eigen::Vector3d(i, i, i3).asDiagonal());
  const double a = DegToRad(0.8), wz = DegToRad(1.0);
  BodyState x;
  x.w_NB_B = Eigen::Vector3d(a, 0.0, wz);
  for (int k = 0; k < kSteps; ++k) x = Rk4Step(body, x, Eigen::Vector3d::Zero(), kStep);
  const double big_omega = (i3 - i) * wz / i;
  const double t = kSteps * kStep;
  EXPECT_NEAR(x.w_NB_B.x(), a * std::cos(big_omega * t), 1e-9 * a);
  EXPECT_NEAR(x.w_NB_B.y(), a * std::sin(big_omega * t), 1e-9 * a);
  EXPECT_NEAR(x.w_NB_B.z(), wz, 1e-15);
}

TEST(RigidBodyTest, ConstantTorqueAboutAPrincipalAxisFromRest) {
  const RigidBody body(Eigen::Vector3d(700, 650, 550).asDiagonal());
  const double torque = 10.0;
  BodyState x;
  for (int k = 0; k < 100; ++k) x = Rk4Step(body, x, Eigen::Vector3d(0, torque, 0), kStep);
  const double t = 100 * kStep;  // 44° turned, ending at 8.8°/s
  EXPECT_NEAR(x.w_NB_B.y(), torque * t / 650.0, 1e-14);
  const double angle = torque * t * t / (2.0 * 650.0);  // θ = τ t² / (2 J)
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()));
  // The rate is exact (linear in t); the angle carries RK4's O(h⁴) truncation.
  EXPECT_LT(expected.angularDistance(x.q_NB), 1e-10);
}

TEST(RigidBodyTest, InertiaIsValidated) {
  Eigen::Matrix3d asymmetric = Eigen::Vector3d(700, 650, 550).asDiagonal();
  asymmetric(0, 1) = 5.0;
  EXPECT_THROW(RigidBody{asymmetric}, ParameterError);
  EXPECT_THROW(RigidBody{Eigen::Matrix3d(Eigen::Vector3d(700, -1, 550).asDiagonal())},
               ParameterError);
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(2, 2) = std::nan("");
  EXPECT_THROW(RigidBody{nan}, ParameterError);
  try {
    RigidBody{asymmetric};
    FAIL() << "an asymmetric inertia was accepted";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.field(), "inertia_kg_m2");
    EXPECT_NE(std::string(error.what()).find("symmetric"), std::string::npos);
  }
}

}  // namespace
}  // namespace heliotrope::dynamics

#include "heliotrope/dynamics/gyro.h"

#include <gtest/gtest.h>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::dynamics {
namespace {

TEST(GyroTest, IdealGyroReadsTheTrueRate) {
  const GyroParams ideal;
  const Eigen::Vector3d w(0.01, -0.002, 0.3);
  EXPECT_TRUE(IsIdeal(ideal));
  EXPECT_EQ(MeasureRate(ideal, w, Eigen::Vector3d(1, 2, 3)), w);  // no noise term at ARW 0
}

TEST(GyroTest, BiasNoiseAndQuantisation) {
  GyroParams p;
  p.bias_rad_s = Eigen::Vector3d(1e-4, 0, 0);
  p.arw_rad_sqrt_s = 2e-4;
  p.sample_period_s = 0.04;  // σ = ARW / √T = 1e-3 rad/s
  const Eigen::Vector3d m = MeasureRate(p, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, -2));
  EXPECT_NEAR(m.x(), 1e-4, 1e-18);
  EXPECT_NEAR(m.y(), 1e-3, 1e-18);
  EXPECT_NEAR(m.z(), -2e-3, 1e-18);
  p = GyroParams{};
  p.quantum_rad_s = 1e-3;
  const Eigen::Vector3d q =
      MeasureRate(p, Eigen::Vector3d(0.0024, -0.0026, 0.0), Eigen::Vector3d::Zero());
  EXPECT_NEAR(q.x(), 0.002, 1e-15);
  EXPECT_NEAR(q.y(), -0.003, 1e-15);
}

TEST(GyroTest, ParametersAreValidated) {
  GyroParams p;
  p.sample_period_s = 0.0;
  EXPECT_THROW(ValidateGyroParams(p), ParameterError);
  p = GyroParams{};
  p.arw_rad_sqrt_s = -1.0;
  EXPECT_THROW(ValidateGyroParams(p), ParameterError);
}

}  // namespace
}  // namespace heliotrope::dynamics

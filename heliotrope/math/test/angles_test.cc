#include "heliotrope/math/angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace heliotrope {
namespace {

TEST(AnglesTest, WrapPiStaysInHalfOpenRange) {
  EXPECT_DOUBLE_EQ(WrapPi(kPi), -kPi);
  EXPECT_DOUBLE_EQ(WrapPi(3.0 * kPi / 2.0), -kPi / 2.0);
  EXPECT_DOUBLE_EQ(WrapPi(-3.0 * kPi / 2.0), kPi / 2.0);
  EXPECT_DOUBLE_EQ(WrapPi(0.25), 0.25);
}

TEST(AnglesTest, WrapTwoPiStaysInHalfOpenRange) {
  EXPECT_DOUBLE_EQ(WrapTwoPi(-kHalfPi), 3.0 * kHalfPi);
  EXPECT_EQ(WrapTwoPi(kTwoPi), 0.0);
  EXPECT_DOUBLE_EQ(WrapTwoPi(5.0 * kPi), kPi);
}

TEST(AnglesTest, AngleBetweenIsAccurateForTinyAndNearlyOppositeVectors) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(AngleBetween(x, Eigen::Vector3d(1.0, 1e-12, 0.0)), 1e-12, 1e-24);
  EXPECT_NEAR(AngleBetween(x, Eigen::Vector3d(-1.0, 1e-12, 0.0)), kPi - 1e-12, 1e-15);
  EXPECT_NEAR(AngleBetween(x, Eigen::Vector3d(0.0, 2.0, 0.0)), kHalfPi, 1e-16);
}

TEST(AnglesTest, SunFromAnglesIsUnitAndInvertsEquationSix) {
  for (double alpha : {0.1, 0.7, 1.2, 1.5}) {
    for (double phi : {0.0, 0.5, 2.0, 4.0, 6.0}) {
      const Eigen::Vector3d s = SunFromAngles(alpha, phi);
      EXPECT_NEAR(s.norm(), 1.0, 1e-15);
      EXPECT_NEAR(OffBoresightAngle(s), alpha, 1e-14);
      EXPECT_NEAR(Azimuth(s), phi, 1e-14);
    }
  }
  EXPECT_EQ(Azimuth(Eigen::Vector3d::UnitX()), 0.0);  // undefined on the boresight: 0
}

TEST(AnglesTest, TryNormalizeHandlesHugeTinyZeroAndNonFinite) {
  const auto huge = TryNormalize(Eigen::Vector3d(1e300, 1e300, 0.0));
  ASSERT_TRUE(huge.has_value());
  EXPECT_NEAR(huge->x(), std::sqrt(0.5), 1e-15);
  const auto tiny = TryNormalize(Eigen::Vector3d(0.0, 4e-320, 0.0));
  ASSERT_TRUE(tiny.has_value());
  EXPECT_EQ(tiny->y(), 1.0);
  EXPECT_FALSE(TryNormalize(Eigen::Vector3d::Zero()).has_value());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {  // a NaN anywhere, whatever the other components
    Eigen::Vector3d v(1.0, 2.0, 3.0);
    v[k] = nan;
    EXPECT_FALSE(TryNormalize(v).has_value()) << k;
    v[k] = -inf;
    EXPECT_FALSE(TryNormalize(v).has_value()) << k;
  }
  EXPECT_FALSE(TryNormalize(Eigen::Vector3d(1.0, inf, 0.0)).has_value());
}

}  // namespace
}  // namespace heliotrope

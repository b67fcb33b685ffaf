// Rng::UniformRotation against what "uniform over SO(3)" means: the rotated body axis is
// uniform on the sphere, and the rotation angle θ ∈ [0, π] has density (1 − cos θ)/π. Each is
// a chi-square test of a fixed seed at significance 1e-4; a sampler that is not uniform (the
// negative controls below) fails the same test.

#include "heliotrope/math/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "heliotrope/math/angles.h"
#include "heliotrope/testing/statistics.h"

namespace heliotrope {
namespace {

using heliotrope::testing::ChiSquareQuantile;

constexpr double kZUpper1e4 = 3.719;  // P(Z > 3.719) = 1e-4

double ChiSquare(const std::vector<double>& observed, const std::vector<double>& expected) {
  double chi2 = 0.0;
  for (std::size_t b = 0; b < observed.size(); ++b) {
    const double d = observed[b] - expected[b];
    chi2 += d * d / expected[b];
  }
  return chi2;
}

// Equal-area bins of the unit sphere: 10 bands of equal width in cos θ (Archimedes: equal
// area) times 12 sectors of φ.
constexpr int kBands = 10, kSectors = 12, kBins = kBands * kSectors;

int SphereBin(const Eigen::Vector3d& v) {
  const int band = std::min(kBands - 1, static_cast<int>((v.z() + 1.0) * 0.5 * kBands));
  double phi = std::atan2(v.y(), v.x());
  if (phi < 0.0) phi += kTwoPi;
  const int sector = std::min(kSectors - 1, static_cast<int>(phi / kTwoPi * kSectors));
  return band * kSectors + sector;
}

double SphereChiSquare(const std::function<Eigen::Quaterniond()>& draw, int axis, int n) {
  std::vector<double> observed(kBins, 0.0);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d v = draw().toRotationMatrix().col(axis);
    observed[static_cast<std::size_t>(SphereBin(v))] += 1.0;
  }
  return ChiSquare(observed, std::vector<double>(kBins, static_cast<double>(n) / kBins));
}

// The rotation angle θ = 2 acos|w| has CDF F(θ) = (θ − sin θ)/π on [0, π]: F(θ) is uniform.
constexpr int kAngleBins = 30;

double AngleChiSquare(const std::function<Eigen::Quaterniond()>& draw, int n) {
  std::vector<double> observed(kAngleBins, 0.0);
  for (int k = 0; k < n; ++k) {
    const double theta = 2.0 * std::acos(std::min(1.0, std::abs(draw().w())));
    const double u = (theta - std::sin(theta)) / kPi;
    observed[static_cast<std::size_t>(
        std::min(kAngleBins - 1, static_cast<int>(u * kAngleBins)))] += 1.0;
  }
  return ChiSquare(observed, std::vector<double>(kAngleBins, static_cast<double>(n) / kAngleBins));
}

constexpr int kDraws = 120000;

class UniformRotationAxisTest : public ::testing::TestWithParam<int> {};

TEST_P(UniformRotationAxisTest, RotatedBodyAxisIsUniformOnTheSphere) {
  Rng rng(977);
  const double chi2 = SphereChiSquare([&] { return rng.UniformRotation(); }, GetParam(), kDraws);
  EXPECT_LT(chi2, ChiSquareQuantile(kBins - 1, kZUpper1e4)) << "axis " << GetParam();
}

INSTANTIATE_TEST_SUITE_P(BodyAxes, UniformRotationAxisTest, ::testing::Values(0, 1, 2));

TEST(UniformRotationTest, RotationAngleHasDensityOneMinusCosOverPi) {
  Rng rng(31337);
  const double chi2 = AngleChiSquare([&] { return rng.UniformRotation(); }, kDraws);
  EXPECT_LT(chi2, ChiSquareQuantile(kAngleBins - 1, kZUpper1e4));
}

TEST(UniformRotationTest, QuaternionsAreUnitAndDeterministic) {
  Rng a(5), b(5);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Quaterniond q = a.UniformRotation();
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_EQ(q.coeffs(), b.UniformRotation().coeffs());
  }
}

TEST(UniformRotationTest, TheTestsRejectSamplersThatAreNotUniform) {
  // Negative controls, so that the tests above can fail: a uniform axis with a uniform angle
  // in [0, π] (too many small rotations), and z-y-z Euler angles drawn uniformly (the body z
  // axis crowds the poles: its cos θ is cos of a uniform angle, not uniform).
  Rng rng(4242);
  const auto naive = [&] {
    const Eigen::Vector3d axis = rng.Normal3().normalized();
    return Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0.0, kPi), axis));
  };
  EXPECT_GT(AngleChiSquare(naive, kDraws), ChiSquareQuantile(kAngleBins - 1, kZUpper1e4));
  const auto euler = [&] {
    return Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0, kTwoPi), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(rng.Uniform(0, kPi), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(rng.Uniform(0, kTwoPi), Eigen::Vector3d::UnitZ()));
  };
  EXPECT_GT(SphereChiSquare(euler, 2, kDraws), ChiSquareQuantile(kBins - 1, kZUpper1e4));
}

}  // namespace
}  // namespace heliotrope

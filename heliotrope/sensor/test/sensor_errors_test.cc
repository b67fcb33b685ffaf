// The non-ideal sensor (docs/specification.md §2, "beyond the paper"), one physical effect per
// test, each against what the effect means on its own: a scale factor multiplies, a bias
// adds, white noise has its mean and variance (seeded, within confidence bounds), the ADC
// puts readings on its grid, the dark threshold zeroes what is below it, and a misaligned
// mount means the cells see the Sun in the rotated frame.

#include "heliotrope/sensor/sensor_errors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/testing/statistics.h"

namespace heliotrope::sensor {
namespace {

constexpr std::array<double, 4> kNoDraw = {0.0, 0.0, 0.0, 0.0};

PyramidSensor SensorWithFullScale(double i_max) {
  PyramidSensorParams p = DefaultPyramidSensorParams();
  p.i_max = i_max;
  return PyramidSensor(p);
}

using heliotrope::testing::ChiSquareQuantile;

// Two-sided significance 1e-4 for each statistical check: z = 3.89.
constexpr double kZ = 3.89;

TEST(SensorErrorsTest, IdealErrorsChangeNothing) {
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  const SensorErrors ideal;
  EXPECT_TRUE(IsIdeal(ideal));
  const Currents i = MeasureCurrents(sensor, SunFromAngles(DegToRad(35.0), DegToRad(20.0)));
  EXPECT_EQ(ApplySensorErrors(sensor, ideal, i, kNoDraw), i);
}

// ---- Scale factor: i (1 + s_n), face by face -------------------------------------------

class ScaleFactorTest : public ::testing::TestWithParam<std::array<double, 4>> {};

TEST_P(ScaleFactorTest, MultipliesEachFaceByOnePlusItsScale) {
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  SensorErrors e;
  e.scale = GetParam();
  EXPECT_FALSE(IsIdeal(e));
  const Currents ideal{0.61, 0.23, 0.47, 0.05};
  const Currents out = ApplySensorErrors(sensor, e, ideal, kNoDraw);
  for (std::size_t n = 0; n < 4; ++n) {
    EXPECT_NEAR(out[n] / ideal[n], 1.0 + e.scale[n], 1e-15) << "face " << n;
  }
  // A dark face stays dark: a scale factor does not light it.
  const Currents dark = ApplySensorErrors(sensor, e, {0.0, 0.0, 0.0, 0.0}, kNoDraw);
  for (double c : dark) EXPECT_EQ(c, 0.0);
}

INSTANTIATE_TEST_SUITE_P(PerFace, ScaleFactorTest,
                         ::testing::Values(std::array<double, 4>{0.01, -0.02, 0.03, -0.04},
                                           std::array<double, 4>{-0.5, 0.0, 0.0, 0.0},
                                           std::array<double, 4>{0.0, 0.0, 0.4, -0.9}));

// ---- Bias: i + b_n; a dark channel reads its bias ---------------------------------------

class BiasTest : public ::testing::TestWithParam<std::array<double, 4>> {};

TEST_P(BiasTest, AddsEachFaceItsBias) {
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  SensorErrors e;
  e.bias = GetParam();
  const Currents ideal{0.61, 0.23, 0.47, 0.35};
  const Currents out = ApplySensorErrors(sensor, e, ideal, kNoDraw);
  const Currents dark = ApplySensorErrors(sensor, e, {0.0, 0.0, 0.0, 0.0}, kNoDraw);
  for (std::size_t n = 0; n < 4; ++n) {
    EXPECT_NEAR(out[n] - ideal[n], e.bias[n], 1e-15) << "face " << n;
    // An unlit cell's channel still reads its bias; a photocell gives no negative current.
    EXPECT_EQ(dark[n], std::max(0.0, e.bias[n])) << "face " << n;
  }
}

INSTANTIATE_TEST_SUITE_P(PerFace, BiasTest,
                         ::testing::Values(std::array<double, 4>{0.002, -0.001, 0.0, 0.004},
                                           std::array<double, 4>{-0.2, 0.1, 0.3, -0.05}));

TEST(SensorErrorsTest, SaturatesAtZeroAndFullScale) {
  const PyramidSensor sensor = SensorWithFullScale(2.5);
  SensorErrors e;
  e.bias = {0.5, -0.5, 0.0, 0.0};
  e.scale = {0.0, 0.0, 0.3, 0.0};
  const Currents out = ApplySensorErrors(sensor, e, {2.2, 0.3, 2.0, 2.5}, kNoDraw);
  EXPECT_EQ(out[0], 2.5);  // 2.7 clips at I_max
  EXPECT_EQ(out[1], 0.0);  // −0.2 clips at 0
  EXPECT_EQ(out[2], 2.5);  // 2.6 clips at I_max
  EXPECT_EQ(out[3], 2.5);  // I_max itself passes
}

// ---- White noise: i + σ z, with z standard normal per face and reading --------------------

class WhiteNoiseTest : public ::testing::TestWithParam<double> {};

TEST_P(WhiteNoiseTest, MeanVarianceAndIndependenceWithinTheirConfidenceBounds) {
  const double sigma = GetParam();
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  SensorErrors e;
  e.noise_sigma = sigma;
  const Currents ideal{0.5, 0.3, 0.7, 0.4};  // ≥ 6σ from 0 and I_max: no clipping
  constexpr int kN = 20000;
  Rng rng(20240611);
  std::array<double, 4> sum{}, sum_sq{};
  std::array<std::vector<double>, 4> dev;
  for (auto& d : dev) d.reserve(kN);
  for (int k = 0; k < kN; ++k) {
    const std::array<double, 4> z{rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
    const Currents out = ApplySensorErrors(sensor, e, ideal, z);
    for (std::size_t n = 0; n < 4; ++n) {
      const double d = out[n] - ideal[n];
      sum[n] += d;
      dev[n].push_back(d);
    }
  }
  const double lo = ChiSquareQuantile(kN - 1, -kZ), hi = ChiSquareQuantile(kN - 1, kZ);
  for (std::size_t n = 0; n < 4; ++n) {
    const double mean = sum[n] / kN;
    // The sample mean of N draws of σ z: within 4σ/√N of zero.
    EXPECT_LE(std::abs(mean), 4.0 * sigma / std::sqrt(static_cast<double>(kN))) << "face " << n;
    for (double d : dev[n]) sum_sq[n] += (d - mean) * (d - mean);
    // (N − 1) s² / σ² is χ² with N − 1 degrees of freedom.
    const double chi2 = sum_sq[n] / (sigma * sigma);
    EXPECT_GT(chi2, lo) << "face " << n;
    EXPECT_LT(chi2, hi) << "face " << n;
  }
  // White: uncorrelated between faces and between consecutive readings (|r| < 4/√N).
  const double bound = 4.0 / std::sqrt(static_cast<double>(kN));
  const auto correlation = [&](const std::vector<double>& a, const std::vector<double>& b,
                               int lag) {
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (int k = lag; k < kN; ++k) {
      ab += a[static_cast<std::size_t>(k)] * b[static_cast<std::size_t>(k - lag)];
      aa += a[static_cast<std::size_t>(k)] * a[static_cast<std::size_t>(k)];
      bb += b[static_cast<std::size_t>(k - lag)] * b[static_cast<std::size_t>(k - lag)];
    }
    return ab / std::sqrt(aa * bb);
  };
  for (std::size_t a = 0; a < 4; ++a) {
    EXPECT_LT(std::abs(correlation(dev[a], dev[a], 1)), bound) << "face " << a << " lag 1";
    for (std::size_t b = a + 1; b < 4; ++b)
      EXPECT_LT(std::abs(correlation(dev[a], dev[b], 0)), bound) << "faces " << a << ", " << b;
  }
}

INSTANTIATE_TEST_SUITE_P(Sigmas, WhiteNoiseTest, ::testing::Values(1e-4, 2e-3, 0.05));

TEST(SensorErrorsTest, NoiseIsSigmaTimesTheDrawOnItsOwnFace) {
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  SensorErrors e;
  e.noise_sigma = 0.01;
  const Currents out = ApplySensorErrors(sensor, e, {0.5, 0.5, 0.5, 0.5}, {1.0, -2.0, 0.5, 3.0});
  EXPECT_NEAR(out[0], 0.51, 1e-15);
  EXPECT_NEAR(out[1], 0.48, 1e-15);
  EXPECT_NEAR(out[2], 0.505, 1e-15);
  EXPECT_NEAR(out[3], 0.53, 1e-15);
}

// ---- ADC: b bits over [0, I_max], 2^b − 1 steps, rounded to the nearest --------------------

struct AdcCase {
  int bits;
  double i_max;
};

void PrintTo(const AdcCase& c, std::ostream* os) { *os << c.bits << " bits, I_max " << c.i_max; }

class AdcTest : public ::testing::TestWithParam<AdcCase> {};

TEST_P(AdcTest, ReadingsLandOnTheGridWithinHalfAStep) {
  const AdcCase c = GetParam();
  const PyramidSensor sensor = SensorWithFullScale(c.i_max);
  SensorErrors e;
  e.adc_bits = c.bits;
  const double levels = std::pow(2.0, c.bits) - 1.0;  // steps between 0 and I_max
  const double step = c.i_max / levels;
  std::set<long> codes;
  constexpr int kSamples = 100000;
  for (int k = 0; k <= kSamples; ++k) {
    const double x = c.i_max * k / kSamples;
    const Currents out = ApplySensorErrors(sensor, e, {x, x, x, x}, kNoDraw);
    const double code = out[0] / step;
    const double nearest = std::round(code);
    ASSERT_NEAR(code, nearest, 1e-6) << "off the grid at " << x;
    ASSERT_GE(nearest, 0.0);
    ASSERT_LE(nearest, levels);
    ASSERT_LE(std::abs(out[0] - x), (0.5 + 1e-6) * step) << "at " << x;
    codes.insert(static_cast<long>(nearest));
  }
  // Both ends of the range are codes, and a fine sweep reaches every code in between.
  EXPECT_EQ(ApplySensorErrors(sensor, e, {0.0, 0.0, 0.0, 0.0}, kNoDraw)[0], 0.0);
  EXPECT_NEAR(ApplySensorErrors(sensor, e, {c.i_max, 0, 0, 0}, kNoDraw)[0], c.i_max,
              1e-15 * c.i_max);
  if (levels <= kSamples / 4) {
    EXPECT_EQ(static_cast<double>(codes.size()), levels + 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, AdcTest,
                         ::testing::Values(AdcCase{1, 1.0}, AdcCase{4, 1.0}, AdcCase{10, 1.0},
                                           AdcCase{12, 2.5}, AdcCase{16, 0.3}, AdcCase{24, 1.0}));

// ---- Dark threshold: a reading below it reads 0 -----------------------------------------

class DarkThresholdTest : public ::testing::TestWithParam<double> {};

TEST_P(DarkThresholdTest, ReadingsBelowItReadZeroTheOthersPass) {
  const double threshold = GetParam();
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  SensorErrors e;
  e.dark_threshold = threshold;
  for (int k = 0; k <= 1000; ++k) {
    const double x = 0.001 * k * 3.0 * threshold;  // 0 … 3 × threshold
    const double out = ApplySensorErrors(sensor, e, {x, 0.0, 0.0, 0.0}, kNoDraw)[0];
    if (x < threshold) {
      EXPECT_EQ(out, 0.0) << x;
    } else {
      EXPECT_EQ(out, x) << x;
    }
  }
  // The threshold itself is not below it.
  EXPECT_EQ(ApplySensorErrors(sensor, e, {threshold, 0.0, 0.0, 0.0}, kNoDraw)[0], threshold);
  // A dark face with a bias below the threshold reads 0: it does not look like Sun.
  e.bias = {0.5 * threshold, 0.99 * threshold, 0.0, 0.0};
  const Currents dark = ApplySensorErrors(sensor, e, {0.0, 0.0, 0.0, 0.0}, kNoDraw);
  for (double c : dark) EXPECT_EQ(c, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Thresholds, DarkThresholdTest, ::testing::Values(1e-4, 0.003, 0.2));

TEST(SensorErrorsTest, ValidationNamesTheField) {
  const auto field = [](const SensorErrors& e) {
    try {
      ValidateSensorErrors(e);
    } catch (const ParameterError& error) {
      return error.field();
    }
    return std::string("accepted");
  };
  SensorErrors e;
  EXPECT_EQ(field(e), "accepted");
  e.scale[2] = -1.0;
  EXPECT_EQ(field(e), "scale");
  e = {};
  e.bias[1] = std::nan("");
  EXPECT_EQ(field(e), "bias");
  e = {};
  e.noise_sigma = -1e-9;
  EXPECT_EQ(field(e), "noise_sigma");
  e = {};
  e.dark_threshold = -1e-9;
  EXPECT_EQ(field(e), "dark_threshold");
  e = {};
  e.adc_bits = 25;
  EXPECT_EQ(field(e), "adc_bits");
}

// ---- Misalignment: the true sensor frame turned by the rotation vector m -------------------

// exp([m]×) by Rodrigues' formula, written out so that it does not share Eigen's AngleAxis
// with the simulation.
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& m) {
  const double theta = m.norm();
  const Eigen::Vector3d k = m / theta;
  Eigen::Matrix3d kx;
  kx << 0.0, -k.z(), k.y(), k.z(), 0.0, -k.x(), -k.y(), k.x(), 0.0;
  return Eigen::Matrix3d::Identity() + std::sin(theta) * kx + (1.0 - std::cos(theta)) * kx * kx;
}

class MisalignmentTest : public ::testing::TestWithParam<Eigen::Vector3d> {};

TEST_P(MisalignmentTest, CellsSeeTheSunInTheRotatedFrame) {
  // The true mount is R_BS · exp([m]×): a direction the nominal frame calls s_S is, in the
  // true sensor frame, exp([m]×)ᵀ s_S, and the currents are the ideal currents of that
  // direction. The model-inverting estimator recovers a direction with 3-4 lit faces
  // exactly from its ideal currents, so the first cycle's estimate must be the rotated
  // direction (and not the nominal one, nor the one rotated the other way).
  const Eigen::Vector3d m = GetParam();
  sim::Scenario s;
  s.estimator_name = "model";
  s.control_enabled = false;
  s.time_limit_s = 0.5;
  s.sensor_misalignment_rad = m;
  const double alpha = DegToRad(30.0), phi = DegToRad(20.0);
  s.q_NB = sim::AttitudeFromSunAngles(alpha, phi, s.sensor_mount.R_BS, s.sun_N);
  const Eigen::Vector3d nominal_S = SunFromAngles(alpha, phi);
  const Eigen::Vector3d true_S = RotationFromVector(m).transpose() * nominal_S;
  const Eigen::Vector3d wrong_way_S = RotationFromVector(m) * nominal_S;

  bool first = true;
  sim::TraceRow row{};
  sim::RunSimulation(s, [&](const sim::TraceRow& r) {
    if (first) row = r, first = false;
  });
  ASSERT_FALSE(first);
  ASSERT_TRUE(row.estimate_valid);
  EXPECT_NEAR(row.alpha_true_rad, alpha, 1e-12);  // the trace's truth is the nominal frame's
  const Eigen::Vector3d estimate_S = SunFromAngles(row.alpha_est_rad, row.phi_est_rad);
  ASSERT_GT(AngleBetween(true_S, nominal_S), 1e-3);  // the case tells them apart
  EXPECT_LE(AngleBetween(estimate_S, true_S), 1e-9);
  EXPECT_GT(AngleBetween(estimate_S, nominal_S), 0.5 * AngleBetween(true_S, nominal_S));
  EXPECT_GT(AngleBetween(estimate_S, wrong_way_S), 0.5 * AngleBetween(true_S, wrong_way_S));

  // The same currents the sensor model gives for that direction: their inversion agrees.
  const PyramidSensor sensor(s.sensor);
  const Currents i = MeasureCurrents(sensor, true_S);
  int lit = 0;
  for (double c : i) lit += c > 0.0;
  EXPECT_EQ(row.lit, lit);
}

INSTANTIATE_TEST_SUITE_P(RotationVectors, MisalignmentTest,
                         ::testing::Values(Eigen::Vector3d(0.0, 0.0, 0.02),
                                           Eigen::Vector3d(0.01, -0.01, 0.01),
                                           Eigen::Vector3d(0.1, 0.05, -0.2)));

}  // namespace
}  // namespace heliotrope::sensor

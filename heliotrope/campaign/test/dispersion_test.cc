#include "heliotrope/campaign/dispersion.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <set>
#include <cmath>
#include <string>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/model_estimator.h"
#include "heliotrope/fault/fault.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"
#include "heliotrope/sensor/sensor_errors.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::campaign {
namespace {

// Pearson's χ² over equiprobable bins of values that should be uniform in [0, 1).
double ChiSquare(const std::vector<double>& u, int bins) {
  std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
  for (double x : u)
    count[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>(x * bins)))] += 1.0;
  const double expected = static_cast<double>(u.size()) / bins;
  double chi2 = 0.0;
  for (double c : count) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}

// χ² with 19 degrees of freedom exceeds 43.82 with probability 0.001.
constexpr double kChi2Limit19 = 43.82;

TEST(DispersionTest, TheConsistencyToleranceIsTheSensorsSpecifiedErrorsAllowance) {
  DispersionParams d;
  EXPECT_NEAR(DispersedConsistencyTolerance(1e-3, d), 1e-3 + 3.0 * 0.014 + 1.0 / 1023.0, 1e-15);
  // The library's default is the default configuration's, rounded up.
  EXPECT_GE(estimation::kDefaultConsistencyTolerance, DispersedConsistencyTolerance(1e-3, d));
  EXPECT_LT(estimation::kDefaultConsistencyTolerance,
            DispersedConsistencyTolerance(1e-3, d) + 1e-4);
  EXPECT_EQ(MakeCase(sim::Scenario{}, d, 1, 0).consistency_tolerance,
            DispersedConsistencyTolerance(1e-3, d));
  d.enabled = false;
  EXPECT_EQ(DispersedConsistencyTolerance(1e-3, d), 1e-3);
}

TEST(DispersionTest, NoReadingOfTheWorstSpecifiedSensorIsInconsistent) {
  // The sensor at the ends of its specified errors — the largest noise σ, the coarsest ADC,
  // every face's bias and scale factor at ±3σ, the dark threshold — over Sun directions
  // uniform on the whole sphere: the model estimator with the campaign's consistency
  // tolerance calls no reading inconsistent, i.e. every reading has a fit within it. The best
  // fit itself (the estimator's search, forced by a tolerance of 1e-12), taken for every
  // tenth reading, shows the margin: below 0.8 of the tolerance, and with noise and ADC alone
  // below a sixth of it.
  const DispersionParams d;
  const double tolerance = DispersedConsistencyTolerance(1e-3, d);
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::ModelEstimator fit(sensor, 1e-12);
  const estimation::ModelEstimator model(sensor, tolerance);
  Rng rng(42);
  double largest = 0.0, largest_noise_only = 0.0;
  int readings = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d sun = rng.Normal3().normalized();
    for (bool calibration : {true, false}) {
      sensor::SensorErrors errors;
      for (int n = 0; n < 4; ++n) {
        const double sign_scale = rng.Uniform() < 0.5 ? -3.0 : 3.0;
        const double sign_bias = rng.Uniform() < 0.5 ? -3.0 : 3.0;
        errors.scale[static_cast<std::size_t>(n)] =
            calibration ? sign_scale * d.sensor_scale_sigma : 0.0;
        errors.bias[static_cast<std::size_t>(n)] =
            calibration ? sign_bias * d.sensor_bias_sigma : 0.0;
      }
      errors.noise_sigma = d.sensor_noise_max;
      errors.adc_bits = d.adc_bits_min;
      errors.dark_threshold = d.dark_threshold;
      const std::array<double, 4> z{rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
      const sensor::Currents i =
          sensor::ApplySensorErrors(sensor, errors, sensor::MeasureCurrents(sensor, sun), z);
      const estimation::SunEstimate e = model.Estimate(i);
      if (e.status == estimation::EstimateStatus::kNoSun) continue;
      ++readings;
      EXPECT_NE(e.status, estimation::EstimateStatus::kInconsistent)
          << i[0] << "," << i[1] << "," << i[2] << "," << i[3];
      if (k % 10 != 0) continue;
      double& worst = calibration ? largest : largest_noise_only;
      worst = std::max(worst, fit.Estimate(i).residual);
    }
  }
  EXPECT_GT(readings, 1800);  // about half the sphere is in view
  EXPECT_LT(largest, 0.8 * tolerance);
  EXPECT_LT(largest_noise_only, tolerance / 6.0);
  RecordProperty("largest_residual", std::to_string(largest));
  RecordProperty("largest_residual_noise_and_adc", std::to_string(largest_noise_only));
}

TEST(DispersionTest, AttitudeIsUniformOverRotations) {
  // For a uniform rotation the rotated +X is uniform on the sphere (its z uniform in [−1, 1],
  // its azimuth uniform), and the rotation angle θ has CDF (θ − sin θ) / π.
  const sim::Scenario base;
  DispersionParams d;
  d.enabled = false;
  std::vector<double> z, azimuth, angle;
  for (long k = 0; k < 20000; ++k) {
    const Eigen::Quaterniond q = MakeCase(base, d, 7, k).q_NB;
    const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
    z.push_back(0.5 * (x.z() + 1.0));
    azimuth.push_back(WrapTwoPi(std::atan2(x.y(), x.x())) / kTwoPi);
    const double theta = 2.0 * std::acos(std::min(1.0, std::abs(q.w())));
    angle.push_back((theta - std::sin(theta)) / kPi);
  }
  EXPECT_LT(ChiSquare(z, 20), kChi2Limit19);
  EXPECT_LT(ChiSquare(azimuth, 20), kChi2Limit19);
  EXPECT_LT(ChiSquare(angle, 20), kChi2Limit19);
}

TEST(DispersionTest, TheChiSquareTestCanFail) {
  // A sampler that is not uniform (uniform Euler-like angles) must be rejected.
  Rng rng(3);
  std::vector<double> z;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(rng.Uniform(0, kTwoPi), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rng.Uniform(0, kPi), Eigen::Vector3d::UnitY()));
    z.push_back(0.5 * ((q * Eigen::Vector3d::UnitX()).z() + 1.0));
  }
  EXPECT_GT(ChiSquare(z, 20), kChi2Limit19);
}

double Sd(const std::vector<double>& v) {
  double mean = 0.0, var = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (double x : v) var += (x - mean) * (x - mean);
  return std::sqrt(var / static_cast<double>(v.size() - 1));
}

TEST(DispersionTest, EveryDispersionIsApplied) {
  const sim::Scenario base;
  const DispersionParams d;
  std::vector<double> rate, scale, bias, noise, misalign, gyro_bias, arw, inertia, thrust,
      thruster_angle;
  std::array<int, 25> bits{};
  const int n = 4000;
  for (long k = 0; k < n; ++k) {
    const sim::Scenario s = MakeCase(base, d, 11, k);
    rate.push_back(s.w_NB_B.x());
    scale.push_back(s.sensor_errors.scale[2]);
    bias.push_back(s.sensor_errors.bias[1]);
    noise.push_back(s.sensor_errors.noise_sigma);
    ++bits[static_cast<std::size_t>(s.sensor_errors.adc_bits)];
    misalign.push_back(s.sensor_misalignment_rad.y());
    gyro_bias.push_back(s.gyro.bias_rad_s.z());
    arw.push_back(s.gyro.arw_rad_sqrt_s);
    inertia.push_back(s.inertia_kg_m2(1, 1) / base.inertia_kg_m2(1, 1) - 1.0);
    thrust.push_back(s.thrusters[5].thrust_n / base.thrusters[5].thrust_n - 1.0);
    thruster_angle.push_back(
        AngleBetween(s.thrusters[5].direction_B, base.thrusters[5].direction_B));
    ASSERT_TRUE(s.model_inertia_kg_m2.has_value());  // the controller keeps the nominal model
    EXPECT_EQ(*s.model_inertia_kg_m2, base.inertia_kg_m2);
  }
  const auto near = [](double measured, double expected) {
    EXPECT_NEAR(measured, expected, 0.06 * expected);
  };
  near(Sd(rate), d.rate_max_rad_s / std::sqrt(3.0));  // uniform in ±max
  near(Sd(scale), d.sensor_scale_sigma);
  near(Sd(bias), d.sensor_bias_sigma);
  near(Sd(noise), d.sensor_noise_max / std::sqrt(12.0));
  near(Sd(misalign), d.sensor_misalignment_sigma_rad);
  near(Sd(gyro_bias), d.gyro_bias_sigma_rad_s);
  near(Sd(arw), d.gyro_arw_max_rad_sqrt_s / std::sqrt(12.0));
  near(Sd(inertia), d.inertia_sigma);
  near(Sd(thrust), d.thrust_sigma);
  // The angle of a 2-D normal offset (the component along the direction does not move it):
  // Rayleigh with mean σ √(π/2).
  double mean_angle = 0.0;
  for (double a : thruster_angle) mean_angle += a / n;
  near(mean_angle, d.thruster_misalignment_sigma_rad * std::sqrt(kPi / 2.0));
  for (int b = 0; b <= 24; ++b) {
    if (b < d.adc_bits_min || b > d.adc_bits_max) {
      EXPECT_EQ(bits[static_cast<std::size_t>(b)], 0) << b;
    } else {
      EXPECT_GT(bits[static_cast<std::size_t>(b)], n / 10) << b;
    }
  }
}

TEST(DispersionTest, DisabledGivesThePapersIdealCase) {
  const sim::Scenario base;
  DispersionParams d;
  d.enabled = false;
  const sim::Scenario s = MakeCase(base, d, 11, 3);
  EXPECT_TRUE(sensor::IsIdeal(s.sensor_errors));
  EXPECT_TRUE(dynamics::IsIdeal(s.gyro));
  EXPECT_EQ(s.inertia_kg_m2, base.inertia_kg_m2);
  EXPECT_EQ(s.sensor_misalignment_rad, Eigen::Vector3d::Zero());
  // The attitude and rate of a case do not depend on the dispersions being on.
  const sim::Scenario on = MakeCase(base, DispersionParams{}, 11, 3);
  EXPECT_EQ(on.q_NB.coeffs(), s.q_NB.coeffs());
  EXPECT_EQ(on.w_NB_B, s.w_NB_B);
}

TEST(DispersionTest, CasesDependOnSeedAndIndexOnly) {
  const sim::Scenario base;
  const DispersionParams d;
  EXPECT_EQ(MakeCase(base, d, 5, 42).q_NB.coeffs(), MakeCase(base, d, 5, 42).q_NB.coeffs());
  EXPECT_NE(MakeCase(base, d, 5, 42).q_NB.coeffs(), MakeCase(base, d, 5, 43).q_NB.coeffs());
  EXPECT_NE(MakeCase(base, d, 6, 42).q_NB.coeffs(), MakeCase(base, d, 5, 42).q_NB.coeffs());
}

TEST(DispersionTest, EveryCaseOfTheWidestAllowedSpreadsIsValid) {
  // At the edge of what ValidateDispersion allows, every draw still gives a scenario that
  // ValidateScenario takes (a scale factor below -1 used to stop the campaign midway).
  const sim::Scenario base;
  DispersionParams d;
  d.rate_max_rad_s = sim::kMaxRateRadS;
  d.sensor_scale_sigma = 0.299;
  d.sensor_bias_sigma = d.sensor_noise_max = 1.0;
  d.dark_threshold = 0.999;
  d.adc_bits_min = 0;
  d.adc_bits_max = 24;
  d.sensor_misalignment_sigma_rad = kPi;
  // (Up to 30 deg is allowed; above about 5 deg some draws leave an axis without a thruster
  // and those cases fail with that reason: RunnerTest covers them.)
  d.thruster_misalignment_sigma_rad = DegToRad(5.0);
  d.inertia_sigma = 0.299;
  d.thrust_sigma = 10.0;
  ASSERT_NO_THROW(ValidateDispersion(d));
  for (long k = 0; k < 2000; ++k) {
    const sim::Scenario s = MakeCase(base, d, 3, k);
    ASSERT_NO_THROW(sim::ValidateScenario(s)) << "case " << k;
    for (double scale : s.sensor_errors.scale) ASSERT_GE(scale, -0.9);
  }
}

TEST(DispersionTest, RefusalsNameTheMemberInSi) {
  // The configuration names the key in its file unit (io/test/config_keys_test.cc); the
  // library names the member, with its value and range in SI.
  const auto refusal = [](DispersionParams d) {
    try {
      ValidateDispersion(d);
    } catch (const ParameterError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  DispersionParams d;
  d.rate_max_rad_s = -1.0;
  EXPECT_EQ(refusal(d), fmt::format("rate_max_rad_s = -1 is not allowed: a finite number in "
                                    "rad/s, 0 <= rate_max_rad_s <= {}",
                                    360.0 * DegToRad(1.0)));
  d = {};
  d.sensor_scale_sigma = 0.3;
  EXPECT_NE(refusal(d).find("sensor_scale_sigma = 0.3 is not allowed"), std::string::npos);
  d = {};
  d.adc_bits_max = 25;
  EXPECT_NE(refusal(d).find("adc_bits_max = 25 is not allowed"), std::string::npos);
  d = {};
  d.gyro_bias_sigma_rad_s = std::nan("");
  EXPECT_NE(refusal(d).find("gyro_bias_sigma_rad_s = nan is not allowed: a finite number in "
                            "rad/s"),
            std::string::npos);
}

// Every draw that a case without an orbit makes, unchanged by an orbit.
void ExpectSameDraws(const sim::Scenario& a, const sim::Scenario& b) {
  RC_ASSERT(a.q_NB.coeffs() == b.q_NB.coeffs());
  RC_ASSERT(a.w_NB_B == b.w_NB_B);
  RC_ASSERT(a.seed == b.seed);
  RC_ASSERT(a.sensor_errors.scale == b.sensor_errors.scale);
  RC_ASSERT(a.sensor_errors.bias == b.sensor_errors.bias);
  RC_ASSERT(a.sensor_errors.noise_sigma == b.sensor_errors.noise_sigma);
  RC_ASSERT(a.sensor_misalignment_rad == b.sensor_misalignment_rad);
  RC_ASSERT(a.gyro.bias_rad_s == b.gyro.bias_rad_s);
  RC_ASSERT(a.inertia_kg_m2 == b.inertia_kg_m2);
  for (std::size_t i = 0; i < a.thrusters.size(); ++i) {
    RC_ASSERT(a.thrusters[i].thrust_n == b.thrusters[i].thrust_n);
    RC_ASSERT(a.thrusters[i].direction_B == b.thrusters[i].direction_B);
  }
}

RC_GTEST_PROP(DispersionProperty, OrbitPhaseAndStartAreInRangeAndReproduce, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const long k = *rc::gen::inRange(0, 1000000);
  DispersionParams d;
  d.enabled = *rc::gen::arbitrary<bool>();
  d.epoch_window_s = *testing::UniformReal(0.0, 100.0 * 86400.0);
  sim::Scenario none;
  none.orbit.true_anomaly_rad = 1.25;
  none.orbit.epoch_offset_s = 3.0;
  sim::Scenario moon = none;
  moon.orbit.central_body = "moon";
  const sim::Scenario a = MakeCase(moon, d, seed, k);
  const sim::Scenario b = MakeCase(moon, d, seed, k);
  RC_ASSERT(a.orbit.true_anomaly_rad == b.orbit.true_anomaly_rad);
  RC_ASSERT(a.orbit.epoch_offset_s == b.orbit.epoch_offset_s);
  RC_ASSERT(a.orbit.true_anomaly_rad >= 0.0);
  RC_ASSERT(a.orbit.true_anomaly_rad < kTwoPi);
  if (d.epoch_window_s > 0.0) {
    RC_ASSERT(a.orbit.epoch_offset_s >= 0.0);
    RC_ASSERT(a.orbit.epoch_offset_s <= d.epoch_window_s);
  } else {
    RC_ASSERT(a.orbit.epoch_offset_s == 3.0);
  }
  // Without an orbit nothing of it is drawn, and the orbit changes no other draw.
  const sim::Scenario c = MakeCase(none, d, seed, k);
  RC_ASSERT(c.orbit.true_anomaly_rad == 1.25);
  RC_ASSERT(c.orbit.epoch_offset_s == 3.0);
  ExpectSameDraws(a, c);
  // Each switch alone: the other's draw stays.
  DispersionParams fixed_phase = d;
  fixed_phase.orbit_phase = false;
  const sim::Scenario e = MakeCase(moon, fixed_phase, seed, k);
  RC_ASSERT(e.orbit.true_anomaly_rad == 1.25);
  RC_ASSERT(e.orbit.epoch_offset_s == a.orbit.epoch_offset_s);
}

TEST(DispersionTest, OrbitPhasesAndStartsAreUniform) {
  DispersionParams d;
  d.epoch_window_s = 30.0 * 86400.0;
  sim::Scenario base;
  base.orbit.central_body = "earth";
  std::vector<double> phase, start;
  for (long k = 0; k < 4000; ++k) {
    const sim::Scenario s = MakeCase(base, d, 5, k);
    phase.push_back(s.orbit.true_anomaly_rad / kTwoPi);
    start.push_back(s.orbit.epoch_offset_s / d.epoch_window_s);
  }
  EXPECT_LT(ChiSquare(phase, 20), kChi2Limit19);
  EXPECT_LT(ChiSquare(start, 20), kChi2Limit19);
}

}  // namespace
}  // namespace heliotrope::campaign

namespace heliotrope::campaign {
namespace {

// With a zero probability nothing is drawn for faults: the case is the one of a campaign
// without the fault keys, whatever the kinds and the window say.
TEST(DispersionFaultTest, AZeroProbabilityDrawsNoFaultAndChangesNothing) {
  DispersionParams d;
  d.fault_kinds = {"gyro:stuck"};
  d.fault_start_min_s = 50.0;
  for (long k = 0; k < 50; ++k) {
    const sim::Scenario a = MakeCase(sim::Scenario{}, DispersionParams{}, 3, k);
    const sim::Scenario b = MakeCase(sim::Scenario{}, d, 3, k);
    EXPECT_TRUE(b.faults.empty());
    EXPECT_EQ(a.q_NB.coeffs(), b.q_NB.coeffs());
    EXPECT_EQ(a.w_NB_B, b.w_NB_B);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.sensor_errors.bias, b.sensor_errors.bias);
  }
}

// At probability 1 every case has one fault, of a configured class, on a component that
// exists, starting in the window on the 0.1 s grid, its value in its class's range; every
// other draw is the fault-free case's. Each class and each index turns up.
TEST(DispersionFaultTest, AtProbabilityOneEveryCaseHasOneFaultInTheWindow) {
  DispersionParams d;
  d.fault_probability = 1.0;
  d.fault_start_min_s = 20.0;
  d.fault_start_max_s = 80.0;
  std::set<std::string> classes, labels_seen;
  std::set<int> thrusters;
  for (long k = 0; k < 2000; ++k) {
    const sim::Scenario clean = MakeCase(sim::Scenario{}, DispersionParams{}, 5, k);
    const sim::Scenario s = MakeCase(sim::Scenario{}, d, 5, k);
    ASSERT_EQ(s.faults.size(), 1u);
    const fault::Fault& f = s.faults[0];
    EXPECT_EQ(s.q_NB.coeffs(), clean.q_NB.coeffs());
    EXPECT_EQ(s.sensor_errors.bias, clean.sensor_errors.bias);
    EXPECT_NO_THROW(sim::ValidateScenario(s)) << fault::Label(f);
    EXPECT_GE(f.start_s, 20.0);
    EXPECT_LE(f.start_s, 80.0);
    EXPECT_EQ(f.start_s, std::round(f.start_s * 10.0) / 10.0) << f.start_s;
    EXPECT_TRUE(std::isinf(f.duration_s));
    classes.insert(fault::ClassName({f.component, f.kind}));
    if (f.component == fault::Component::kThruster) thrusters.insert(f.index);
    if (f.component == fault::Component::kCell && f.kind == fault::Kind::kScale) {
      EXPECT_GE(f.value, 0.5);
      EXPECT_LT(f.value, 1.5);
    }
    if (f.component == fault::Component::kGyro && f.kind == fault::Kind::kBiasStep) {
      EXPECT_LE(std::abs(f.value), DegToRad(1.0));
    }
  }
  EXPECT_EQ(classes.size(), fault::AllClasses().size());
  EXPECT_EQ(thrusters.size(), 12u);
}

// Common random numbers: at any probability a faulty case has the fault it has at
// probability 1, and the share of faulty cases is the probability (binomial, 4 sigma).
TEST(DispersionFaultTest, TheProbabilityOnlyChoosesWhichCasesHaveTheirFault) {
  DispersionParams all, some;
  all.fault_probability = 1.0;
  some.fault_probability = 0.3;
  const long n = 4000;
  long faulty = 0;
  for (long k = 0; k < n; ++k) {
    const sim::Scenario s = MakeCase(sim::Scenario{}, some, 8, k);
    if (s.faults.empty()) continue;
    ++faulty;
    EXPECT_EQ(fault::Label(s.faults[0]),
              fault::Label(MakeCase(sim::Scenario{}, all, 8, k).faults[0]));
  }
  const double sigma = std::sqrt(n * 0.3 * 0.7);
  EXPECT_NEAR(static_cast<double>(faulty), 0.3 * n, 4.0 * sigma);
}

// A configured fault stays, and the drawn one comes after it.
TEST(DispersionFaultTest, TheConfiguredFaultsComeFirst) {
  sim::Scenario base;
  base.faults.push_back({fault::Component::kCell, 1, fault::Kind::kDead, 5.0});
  DispersionParams d;
  d.fault_probability = 1.0;
  d.fault_kinds = {"thruster:stuck_on"};
  const sim::Scenario s = MakeCase(base, d, 1, 0);
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(fault::Label(s.faults[0]), "cell1:dead@5");
  EXPECT_EQ(s.faults[1].kind, fault::Kind::kStuckOn);
}

TEST(DispersionFaultTest, TheFaultKeysAreValidated) {
  const auto field_of = [](const DispersionParams& d) {
    try {
      ValidateDispersion(d);
    } catch (const ParameterError& error) {
      return error.field();
    }
    return std::string("ok");
  };
  DispersionParams d;
  EXPECT_EQ(field_of(d), "ok");
  d.fault_kinds = {"cell:dead", "pump:dead"};
  EXPECT_EQ(field_of(d), "fault_kinds");
  d.fault_kinds = {"cell:dead", "cell:dead"};
  EXPECT_EQ(field_of(d), "fault_kinds");
  d.fault_kinds = {};
  EXPECT_EQ(field_of(d), "fault_kinds");
  d = DispersionParams{};
  d.fault_probability = 1.5;
  EXPECT_EQ(field_of(d), "fault_probability");
  d = DispersionParams{};
  d.fault_start_min_s = 100.0;
  d.fault_start_max_s = 50.0;
  EXPECT_EQ(field_of(d), "fault_start_max_s");
}

}  // namespace
}  // namespace heliotrope::campaign

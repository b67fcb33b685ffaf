#include "heliotrope/study/compare.h"

#include <gtest/gtest.h>

#include "heliotrope/core/parameter_error.h"

namespace heliotrope::study {
namespace {

const CompareRow& Find(const std::vector<CompareRow>& rows, const std::string& estimator,
                       const std::string& condition, double alpha_lo) {
  for (const auto& r : rows) {
    if (r.estimator == estimator && r.condition == condition && r.alpha_lo_deg == alpha_lo)
      return r;
  }
  throw std::runtime_error("row not found");
}

TEST(CompareTest, EveryEstimatorBandAndCondition) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  CompareOptions o;
  o.alpha_step_deg = 2.0;
  o.phi_step_deg = 3.0;
  o.threads = 2;
  const auto rows = CompareEstimators(sensor, {"paper", "model", "wls"}, o);
  ASSERT_EQ(rows.size(), 18u);
  // The paper's claim and ours, on the grid: exact below α_gr; the model also exact in the
  // unique band above α_M + 4°, so its 70-90° maximum is far below the paper's.
  EXPECT_LT(Find(rows, "paper", "ideal", 0.0).max_err_deg, 1e-6);
  EXPECT_LT(Find(rows, "model", "ideal", 0.0).max_err_deg, 1e-6);
  EXPECT_LT(Find(rows, "model", "ideal", 70.0).max_err_deg,
            0.6 * Find(rows, "paper", "ideal", 70.0).max_err_deg);
  for (const auto& r : rows) EXPECT_GT(r.points, 0) << r.estimator << " " << r.condition;
}

TEST(CompareTest, ErrorsGrowSmoothlyWithTheNoise) {
  // The 95th-percentile error below α_gr grows with σ, roughly in proportion, for every
  // estimator that is exact there without noise.
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  for (const std::string name : {"paper", "model"}) {
    double previous = 0.0;
    for (double noise : {0.0005, 0.001, 0.002, 0.004, 0.008}) {
      CompareOptions o;
      o.alpha_step_deg = 1.0;
      o.phi_step_deg = 2.0;
      o.noise = noise;
      o.adc_bits = 0;
      o.threads = 2;
      const double p95 = Find(CompareEstimators(sensor, {name}, o), name, "noisy", 0.0).p95_err_deg;
      EXPECT_GT(p95, previous) << name << " " << noise;
      if (previous > 0.0) {
        EXPECT_LT(p95, 3.5 * previous) << name << " " << noise;  // ~2× per doubling
      }
      previous = p95;
    }
  }
}

TEST(CompareTest, OptionsAreValidated) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  CompareOptions o;
  o.noise = -1.0;
  EXPECT_THROW(CompareEstimators(sensor, {"paper"}, o), ParameterError);
  o = CompareOptions{};
  EXPECT_THROW(CompareEstimators(sensor, {"kalman"}, o), ParameterError);
}

}  // namespace
}  // namespace heliotrope::study

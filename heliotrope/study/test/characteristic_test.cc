#include "heliotrope/study/characteristic.h"

#include <gtest/gtest.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::study {
namespace {

TEST(CharacteristicTest, SweepsFromMinusNinetyToNinetyInclusive) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const auto rows = ComputeCharacteristic(sensor, 0.1);
  ASSERT_EQ(rows.size(), 1801u);
  EXPECT_EQ(rows.front().alpha_deg, -90.0);
  EXPECT_EQ(rows[900].alpha_deg, 0.0);
  EXPECT_EQ(rows[903].alpha_deg, 0.3);
  EXPECT_EQ(rows.back().alpha_deg, 90.0);
  const auto odd = ComputeCharacteristic(sensor, 7.0);
  EXPECT_EQ(odd.back().alpha_deg, 90.0);
  EXPECT_EQ(odd[odd.size() - 2].alpha_deg, 85.0);
}

TEST(CharacteristicTest, SummaryFindsTheJumpThePeakAndTheSymmetry) {
  const sensor::PyramidSensorParams p = sensor::DefaultPyramidSensorParams();
  const sensor::PyramidSensor sensor(p);
  const CharacteristicSummary s = SummarizeCharacteristic(ComputeCharacteristic(sensor, 0.01));
  const double alpha2_deg = RadToDeg(p.beta - p.eps_pr);  // −17.2077°
  EXPECT_GE(s.first_lit_alpha_deg, alpha2_deg);
  EXPECT_LT(s.first_lit_alpha_deg, alpha2_deg + 0.01);
  EXPECT_NEAR(s.jump_value, std::cos(p.eps_pr), 1e-3);
  EXPECT_NEAR(s.peak_alpha_deg, RadToDeg(p.beta), 0.005);
  EXPECT_NEAR(s.peak_value, 1.0, 1e-8);
  EXPECT_LT(s.max_odd_residual, 1e-15);
}

TEST(CharacteristicTest, StepIsValidated) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  EXPECT_THROW(ComputeCharacteristic(sensor, 0.0), ParameterError);
  EXPECT_THROW(ComputeCharacteristic(sensor, -1.0), ParameterError);
  EXPECT_THROW(ComputeCharacteristic(sensor, 181.0), ParameterError);
  EXPECT_THROW(ComputeCharacteristic(sensor, std::nan("")), ParameterError);
}

}  // namespace
}  // namespace heliotrope::study

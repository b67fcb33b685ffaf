#include "heliotrope/estimation/sun_estimate.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/registry.h"

namespace heliotrope::estimation {
namespace {

TEST(SunEstimateTest, StatusNamesAreTheDocumentedOnes) {
  EXPECT_EQ(StatusName(EstimateStatus::kOk), "ok");
  EXPECT_EQ(StatusName(EstimateStatus::kNoSun), "no_sun");
  EXPECT_EQ(StatusName(EstimateStatus::kNotFinite), "not_finite");
  EXPECT_EQ(StatusName(EstimateStatus::kNegative), "negative");
  EXPECT_EQ(StatusName(EstimateStatus::kOverRange), "over_range");
}

TEST(SunEstimateTest, DescriptionsNameTheCurrentAndTheRule) {
  const sensor::Currents currents{0.1, -0.25, 0.1, 0.1};
  SunEstimate e;
  e.status = CheckCurrents(currents, 2.0, &e.bad_face);
  EXPECT_EQ(e.status, EstimateStatus::kNegative);
  const std::string why = DescribeStatus(e, currents, 2.0);
  EXPECT_NE(why.find("i2 = -0.25"), std::string::npos) << why;
  EXPECT_NE(why.find(">= 0"), std::string::npos) << why;

  const sensor::Currents over{0.1, 0.1, 2.5, 0.1};
  e.status = CheckCurrents(over, 2.0, &e.bad_face);
  const std::string why_over = DescribeStatus(e, over, 2.0);
  EXPECT_NE(why_over.find("i3 = 2.5"), std::string::npos) << why_over;
  EXPECT_NE(why_over.find("I_max = 2"), std::string::npos) << why_over;
}

TEST(SunEstimateTest, TheFirstBadFaceDecides) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int face = 0;
  EXPECT_EQ(CheckCurrents({-1.0, nan, 0.0, 0.0}, 1.0, &face), EstimateStatus::kNegative);
  EXPECT_EQ(face, 0);
}

TEST(RegistryTest, PaperIsKnownAndOthersAreRejectedWithTheList) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  EXPECT_EQ(MakeEstimator("paper", sensor)->name(), "paper");
  try {
    MakeEstimator("kalman", sensor);
    FAIL();
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string(error.what()).find("paper"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("kalman"), std::string::npos);
  }
}

}  // namespace
}  // namespace heliotrope::estimation

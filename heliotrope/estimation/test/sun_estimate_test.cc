#include "heliotrope/estimation/sun_estimate.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::estimation {
namespace {

TEST(SunEstimateTest, StatusNamesAreTheDocumentedOnes) {
  EXPECT_EQ(StatusName(EstimateStatus::kOk), "ok");
  EXPECT_EQ(StatusName(EstimateStatus::kNoSun), "no_sun");
  EXPECT_EQ(StatusName(EstimateStatus::kNotFinite), "not_finite");
  EXPECT_EQ(StatusName(EstimateStatus::kNegative), "negative");
  EXPECT_EQ(StatusName(EstimateStatus::kOverRange), "over_range");
  EXPECT_EQ(StatusName(EstimateStatus::kInconsistent), "inconsistent");
}

TEST(SunEstimateTest, AnInconsistentReadingIsDescribedByItsResidualAndTheTolerance) {
  SunEstimate e;
  e.status = EstimateStatus::kInconsistent;
  e.residual = 0.1;
  const std::string why = DescribeStatus(e, {0.1, 0.1, 0.0, 0.0}, 1.0, 0.044);
  EXPECT_NE(why.find("no Sun direction"), std::string::npos) << why;
  EXPECT_NE(why.find("0.1 I_max"), std::string::npos) << why;
  EXPECT_NE(why.find("0.044 I_max"), std::string::npos) << why;
}

std::vector<sensor::PyramidSensorParams> Sensors() {
  const auto p = [](double b, double am, double ep) {
    return sensor::PyramidSensorParams{DegToRad(b), DegToRad(am), DegToRad(ep), 1.0};
  };
  return {sensor::DefaultPyramidSensorParams(), p(60.0, 65.0, 80.0), p(55.0, 60.0, 89.0),
          p(80.0, 45.0, 60.0)};
}

// The plain model's miss: the largest |i_model − i| / I_max.
double PlainMiss(const sensor::PyramidSensor& sensor, const sensor::Currents& i,
                 const Eigen::Vector3d& sun) {
  const sensor::Currents model = sensor::MeasureCurrents(sensor, sun);
  double miss = 0.0;
  for (int n = 0; n < 4; ++n) miss = std::max(miss, std::abs(model[n] - i[n]));
  return miss / sensor.params().i_max;
}

RC_GTEST_PROP(ModelResidualProperty, ZeroForTheModelsOwnCurrentsOverTheWholeSphere, ()) {
  const auto all = Sensors();
  const sensor::PyramidSensor sensor(all[*rc::gen::inRange<std::size_t>(0, all.size())]);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, kPi);
  RC_ASSERT(ModelResidual(sensor, sensor::MeasureCurrents(sensor, sun), sun) <= 1e-15);
}

RC_GTEST_PROP(ModelResidualProperty, NeverAboveThePlainMissAndEqualAwayFromTheCutOff, ()) {
  const auto all = Sensors();
  const sensor::PyramidSensor sensor(all[*rc::gen::inRange<std::size_t>(0, all.size())]);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, DegToRad(89.0));
  sensor::Currents i = sensor::MeasureCurrents(sensor, sun);
  bool away = sensor.IlluminationFromCosAlpha(sun.x()) >= 0.5;
  for (int n = 0; n < 4; ++n) {
    const double u = sensor.normals()[static_cast<std::size_t>(n)].dot(sun);
    away = away && (u >= sensor.cos_eps_pr() + 0.05 || u <= 0.5 * sensor.cos_eps_pr());
    const double miss = *testing::UniformReal(0.0, 0.02);
    i[static_cast<std::size_t>(n)] +=
        i[static_cast<std::size_t>(n)] > 0.0 || miss < 0.01 ? miss : 0.0;
  }
  const double residual = ModelResidual(sensor, i, sun);
  RC_ASSERT(residual <= PlainMiss(sensor, i, sun) + 1e-15);
  if (away) RC_ASSERT(std::abs(residual - PlainMiss(sensor, i, sun)) <= 1e-15);
}

TEST(ModelResidualTest, AFaceAtItsCutOffFitsLitOrDark) {
  // The Sun where face 3 is just past its cut-off (ε_3 a hair below ε_PR): it reads its lit
  // value K cos ε_PR, or, with noise, 0. Both fit; the plain model misses the second by
  // K cos ε_PR.
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const double c = sensor.cos_eps_pr();
  // On the azimuth of face 4 (−Y), n_3 · s = cos α cos β − sin α sin β = cos(α + β).
  const double alpha = std::acos(c + 1e-12) - sensor.params().beta;
  const Eigen::Vector3d sun = SunFromAngles(alpha, kPi);
  ASSERT_NEAR(sensor.normals()[2].dot(sun), c + 1e-12, 1e-13);
  sensor::Currents lit = sensor::MeasureCurrents(sensor, sun);
  ASSERT_GT(lit[2], 0.0);
  EXPECT_LE(ModelResidual(sensor, lit, sun), 1e-15);
  sensor::Currents dark = lit;
  dark[2] = 0.0;
  EXPECT_LE(ModelResidual(sensor, dark, sun), 1e-11);
  EXPECT_GT(PlainMiss(sensor, dark, sun), 0.05);
}

TEST(SunEstimateTest, DescriptionsNameTheCurrentAndTheRule) {
  const sensor::Currents currents{0.1, -0.25, 0.1, 0.1};
  SunEstimate e;
  e.status = CheckCurrents(currents, 2.0, &e.bad_face);
  EXPECT_EQ(e.status, EstimateStatus::kNegative);
  const std::string why = DescribeStatus(e, currents, 2.0, kDefaultConsistencyTolerance);
  EXPECT_NE(why.find("i2 = -0.25"), std::string::npos) << why;
  EXPECT_NE(why.find(">= 0"), std::string::npos) << why;

  const sensor::Currents over{0.1, 0.1, 2.5, 0.1};
  e.status = CheckCurrents(over, 2.0, &e.bad_face);
  const std::string why_over = DescribeStatus(e, over, 2.0, kDefaultConsistencyTolerance);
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

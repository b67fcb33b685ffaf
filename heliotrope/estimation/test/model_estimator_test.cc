#include "heliotrope/estimation/model_estimator.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>

#include "heliotrope/estimation/wls_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::estimation {
namespace {

using sensor::MeasureCurrents;
using sensor::PyramidSensor;
using sensor::PyramidSensorParams;

const double kExact = DegToRad(1e-6);

std::vector<PyramidSensorParams> Sensors() {
  const auto p = [](double b, double am, double ep) {
    return PyramidSensorParams{DegToRad(b), DegToRad(am), DegToRad(ep), 1.0};
  };
  return {sensor::DefaultPyramidSensorParams(), p(60.0, 65.0, 80.0), p(67.8, 80.0, 88.0),
          p(55.0, 75.0, 85.0)};
}

RC_GTEST_PROP(ModelEstimatorProperty, UniqueMeansExactAndAmbiguousHoldsTheTruth, ()) {
  const auto sensors = Sensors();
  const PyramidSensor sensor(sensors[*rc::gen::inRange<std::size_t>(0, sensors.size())]);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, DegToRad(89.5));
  const sensor::Currents i = MeasureCurrents(sensor, sun);
  const ModelEstimator model(sensor);
  const SunEstimate e = model.Estimate(i);
  RC_PRE(e.ok());
  RC_ASSERT(std::abs(e.sun_S.norm() - 1.0) < 1e-12);
  if (e.arc) {
    // One lit face: the truth lies on the arc, between its ends, within the spread.
    RC_ASSERT(e.n_candidates == 2);
    RC_ASSERT(AngleBetween(sun, e.candidates[0]) <= e.spread_rad + 1e-6);
    RC_ASSERT(AngleBetween(sun, e.candidates[1]) <= e.spread_rad + 1e-6);
    RC_ASSERT(e.arc_length_rad >= e.spread_rad - 1e-9);
    return;
  }
  if (e.unique) {
    RC_ASSERT(AngleBetween(e.sun_S, sun) <= 6e-8);  // the two-face root's conditioning near α_gr
    return;
  }
  double nearest = kPi;
  for (int k = 0; k < e.n_candidates; ++k)
    nearest = std::min(nearest, AngleBetween(e.candidates[static_cast<std::size_t>(k)], sun));
  RC_ASSERT(nearest <= 6e-8);
  double spread = 0.0;
  for (int a = 0; a < e.n_candidates; ++a)
    for (int b = a + 1; b < e.n_candidates; ++b)
      spread = std::max(spread, AngleBetween(e.candidates[static_cast<std::size_t>(a)],
                                             e.candidates[static_cast<std::size_t>(b)]));
  RC_ASSERT(std::abs(spread - e.spread_rad) < 1e-12);
  // Every candidate reproduces the readings.
  for (int k = 0; k < e.n_candidates; ++k) {
    const sensor::Currents again =
        MeasureCurrents(sensor, e.candidates[static_cast<std::size_t>(k)]);
    for (int n = 0; n < 4; ++n) RC_ASSERT(std::abs(again[n] - i[n]) < 1e-6);
  }
}

TEST(ModelEstimatorTest, ExactWhereThePapersRecoveryFailsInTheShadedBand) {
  // SPEC §3: with two lit faces the solution is unique from about α = 74° on.
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const ModelEstimator model(sensor);
  for (double alpha_deg : {74.5, 75.0, 76.0}) {
    for (double phi_deg : {30.0, 45.0, 200.0}) {
      const Eigen::Vector3d sun = SunFromAngles(DegToRad(alpha_deg), DegToRad(phi_deg));
      const SunEstimate e = model.Estimate(MeasureCurrents(sensor, sun));
      EXPECT_EQ(e.lit, 2);
      EXPECT_TRUE(e.unique) << alpha_deg << " " << phi_deg;
      EXPECT_LT(AngleBetween(e.sun_S, sun), kExact) << alpha_deg << " " << phi_deg;
    }
  }
  // The test turn's start (85°, 30°): the paper's recovery errs by ~70°; the model's arc
  // pick by a few degrees at most.
  const Eigen::Vector3d edge = SunFromAngles(DegToRad(85.0), DegToRad(30.0));
  const SunEstimate e = model.Estimate(MeasureCurrents(sensor, edge));
  EXPECT_LT(AngleBetween(e.sun_S, edge), DegToRad(5.0));
}

TEST(ModelEstimatorTest, AmbiguityJustAboveAlphaGrIsReportedWithItsSpread) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const Eigen::Vector3d sun = SunFromAngles(DegToRad(65.0), DegToRad(45.0));
  const SunEstimate e = ModelEstimator(sensor).Estimate(MeasureCurrents(sensor, sun));
  EXPECT_FALSE(e.unique);
  EXPECT_EQ(e.n_candidates, 2);
  EXPECT_NEAR(RadToDeg(e.spread_rad), 10.0,
              1e-9);  // the mirror through the normals' plane: 2(α − α_gr)
}

TEST(ModelEstimatorTest, BadAndNoisyInputsGiveUnitVectors) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const ModelEstimator model(sensor);
  const WlsEstimator wls(sensor);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const sensor::Currents& i :
       {sensor::Currents{nan, 0, 0, 0}, sensor::Currents{0.5, 0.5, 0, 0},
        sensor::Currents{1, 0, 1, 0}, sensor::Currents{1e-300, 0, 0, 0},
        sensor::Currents{0.3, 0.31, 0.29, 0.3}, sensor::Currents{0, 0, 0, 0}}) {
    for (const SunEstimator* est :
         {static_cast<const SunEstimator*>(&model), static_cast<const SunEstimator*>(&wls)}) {
      const SunEstimate e = est->Estimate(i);
      EXPECT_TRUE(e.sun_S.allFinite()) << est->name();
      EXPECT_NEAR(e.sun_S.norm(), 1.0, 1e-12) << est->name();
    }
  }
}

RC_GTEST_PROP(EstimatorsProperty, NoisyCurrentsNeverGiveNaN, ()) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  sensor::Currents i{};
  for (double& x : i) x = *rc::gen::oneOf(rc::gen::just(0.0), testing::UniformReal(0.0, 1.0));
  for (const auto& e : {ModelEstimator(sensor).Estimate(i), WlsEstimator(sensor).Estimate(i)}) {
    RC_ASSERT(e.sun_S.allFinite());
    RC_ASSERT(std::abs(e.sun_S.norm() - 1.0) < 1e-12);
  }
}

TEST(WlsEstimatorTest, ExactWithThreeOrFourLitFacesUnshaded) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const WlsEstimator wls(sensor);
  for (double alpha_deg : {0.0, 10.0, 20.0}) {
    const Eigen::Vector3d sun = SunFromAngles(DegToRad(alpha_deg), DegToRad(10.0));
    const SunEstimate e = wls.Estimate(MeasureCurrents(sensor, sun));
    ASSERT_GE(e.lit, 3);
    EXPECT_LT(AngleBetween(e.sun_S, sun), 1e-12);
  }
  // One lit face: its normal.
  EXPECT_LT(AngleBetween(wls.Estimate({0, 0, 0.4, 0}).sun_S, sensor.normals()[2]), 1e-15);
}

}  // namespace
}  // namespace heliotrope::estimation

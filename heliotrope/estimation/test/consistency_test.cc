#include "heliotrope/estimation/consistency.h"

#include <gtest/gtest.h>

#include <cmath>

#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::estimation {
namespace {

TEST(ConsistencyTest, ReproducesReadingsIsTheModelsMissWithinTheTolerance) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const Eigen::Vector3d sun = SunFromAngles(DegToRad(30.0), DegToRad(20.0));
  sensor::Currents i = sensor::MeasureCurrents(sensor, sun);
  EXPECT_TRUE(ReproducesReadings(sensor, i, sun, 1e-12));
  i[2] += 2e-3;  // one face off by 2e-3 I_max
  EXPECT_FALSE(ReproducesReadings(sensor, i, sun, 1e-3));
  EXPECT_TRUE(ReproducesReadings(sensor, i, sun, 3e-3));
}

TEST(ConsistencyTest, GuardKeepsExactEstimatesAndReplacesInconsistentOnes) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const PaperEstimator estimator(sensor);
  // Below α_gr the estimate is exact and kept as it is.
  const Eigen::Vector3d good = SunFromAngles(DegToRad(50.0), DegToRad(45.0));
  const sensor::Currents ig = sensor::MeasureCurrents(sensor, good);
  const GuardedEstimate kept = GuardEstimate(sensor, ig, estimator.Estimate(ig), 1e-3);
  EXPECT_TRUE(kept.consistent);
  EXPECT_LT(AngleBetween(kept.sun_S, good), 1e-12);
  // The mirror ambiguity just above α_gr reproduces all readings: kept, too.
  const Eigen::Vector3d mirror = SunFromAngles(DegToRad(65.0), DegToRad(45.0));
  const sensor::Currents im = sensor::MeasureCurrents(sensor, mirror);
  EXPECT_TRUE(GuardEstimate(sensor, im, estimator.Estimate(im), 1e-3).consistent);
  // The test turn's start (85°, 30°): the estimate lies across the boresight (φ ≈ 239°) and
  // is replaced by a vector in the lit faces' quadrant.
  const Eigen::Vector3d edge = SunFromAngles(DegToRad(85.0), DegToRad(30.0));
  const sensor::Currents ie = sensor::MeasureCurrents(sensor, edge);
  const SunEstimate bad = estimator.Estimate(ie);
  EXPECT_GT(std::abs(WrapPi(bad.phi() - DegToRad(30.0))), DegToRad(90.0));
  const GuardedEstimate guard = GuardEstimate(sensor, ie, bad, 1e-3);
  EXPECT_FALSE(guard.consistent);
  EXPECT_GT(RadToDeg(Azimuth(guard.sun_S)), 0.0);
  EXPECT_LT(RadToDeg(Azimuth(guard.sun_S)), 90.0);
  EXPECT_NEAR(guard.sun_S.norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace heliotrope::estimation

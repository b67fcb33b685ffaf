#include "heliotrope/estimation/model_estimator.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/estimation/tracking_estimator.h"
#include "heliotrope/estimation/wls_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"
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
  // docs/specification.md §3: with two lit faces the solution is unique from about α = 74° on.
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

TEST(ModelEstimatorTest, CurrentsThatNoDirectionGivesAreInconsistent) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const double tolerance = kDefaultConsistencyTolerance;
  const ModelEstimator model(sensor, tolerance);
  struct Case {
    sensor::Currents currents;
    double best_fit;  // the least residual any direction has
  };
  const Case cases[] = {
      // Opposite faces lit, the other two dark: within 0.1 only with one of the two dark.
      {{0.1, 0.1, 0.0, 0.0}, 0.1},
      {{0.0, 0.0, 0.05, 0.05}, 0.05},
      // All four at I_max: together they give at most cos β each, on the boresight.
      {{1.0, 1.0, 1.0, 1.0}, 1.0 - sensor.cos_beta()},
  };
  for (const Case& c : cases) {
    const SunEstimate e = model.Estimate(c.currents);
    EXPECT_EQ(e.status, EstimateStatus::kInconsistent) << StatusName(e.status);
    EXPECT_NEAR(e.residual, c.best_fit, 1e-6);
    EXPECT_EQ(e.sun_S, Eigen::Vector3d::UnitX());
    EXPECT_EQ(e.n_candidates, 0);
    EXPECT_EQ(e.lit, static_cast<int>(std::count_if(c.currents.begin(), c.currents.end(),
                                                    [](double i) { return i > 0.0; })));
    // The paper's method answers as the paper does; its answer misses by at least as much.
    const SunEstimate paper = PaperEstimator(sensor).Estimate(c.currents);
    EXPECT_TRUE(paper.ok());
    EXPECT_GE(ModelResidual(sensor, c.currents, paper.sun_S), c.best_fit - 1e-6);
  }
  // Currents that look odd but are a direction in the shaded band (α = 76.5°, φ = 135°).
  const SunEstimate odd = model.Estimate({0.5, 0.0, 0.0, 0.5});
  ASSERT_TRUE(odd.ok()) << StatusName(odd.status);
  EXPECT_LE(odd.residual, 1e-3);
  EXPECT_NEAR(RadToDeg(odd.phi()), 135.0, 0.5);
}

TEST(ModelEstimatorTest, AReadingItsClosedFormMissesIsFoundBySearch) {
  // A face lit by noise above the dark threshold (0.012 on face 2, which the truth, α = 58°,
  // φ = 123.5°, leaves dark): the three-face solution is tens of degrees off and misses the
  // readings by a fifth of I_max; the search finds a direction near the truth that misses
  // them by less than that face's 0.012.
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const Eigen::Vector3d truth = SunFromAngles(DegToRad(57.97), DegToRad(123.5));
  sensor::Currents i = MeasureCurrents(sensor, truth);
  ASSERT_EQ(i[1], 0.0);
  i[1] = 0.012;
  const SunEstimate closed_form = PaperEstimator(sensor).Estimate(i);  // the same three faces
  EXPECT_GT(AngleBetween(closed_form.sun_S, truth), DegToRad(20.0));
  EXPECT_GT(ModelResidual(sensor, i, closed_form.sun_S), 0.15);
  const SunEstimate e = ModelEstimator(sensor).Estimate(i);
  ASSERT_TRUE(e.ok()) << StatusName(e.status);
  EXPECT_LE(e.residual, 0.012);
  EXPECT_LT(AngleBetween(e.sun_S, truth), DegToRad(5.0));
  EXPECT_EQ(e.residual, ModelResidual(sensor, i, e.sun_S));
}

// The least residual over a grid of directions (1° in α, 2° in φ).
double GridBestFit(const PyramidSensor& sensor, const sensor::Currents& i) {
  double best = ModelResidual(sensor, i, Eigen::Vector3d::UnitX());
  for (int a = 1; a <= 90; ++a) {
    for (int p = 0; p < 180; ++p)
      best = std::min(best, ModelResidual(sensor, i, SunFromAngles(DegToRad(a), DegToRad(2 * p))));
  }
  return best;
}

TEST(ModelEstimatorTest,
     EveryReadingIsFittedWithinTheToleranceOrInconsistentWithNoDirectionFitting) {
  // Random currents: arbitrary ones (mostly inconsistent) and the model's own moved by up to
  // 0.1 I_max per face (on both sides of the tolerance). Either the estimate is ok and the
  // model there gives back the currents within the tolerance, or the status is inconsistent,
  // the residual is above the tolerance, and no direction of a grid fits within it.
  const double tolerance = kDefaultConsistencyTolerance;
  Rng rng(20240611);
  int inconsistent = 0, ok = 0;
  for (const auto& params : Sensors()) {
    const PyramidSensor sensor(params);
    const ModelEstimator model(sensor, tolerance);
    const TrackingEstimator tracking(sensor, tolerance);
    for (int k = 0; k < 30; ++k) {
      sensor::Currents i{};
      if (k % 2 == 0) {
        for (double& x : i) x = rng.Uniform() < 0.3 ? 0.0 : rng.Uniform();
      } else {
        const Eigen::Vector3d sun = SunFromAngles(std::acos(rng.Uniform()), kTwoPi * rng.Uniform());
        i = MeasureCurrents(sensor, sun);
        for (double& x : i) x = std::clamp(x + 0.1 * rng.Uniform(-1.0, 1.0), 0.0, 1.0);
      }
      const SunEstimate e = model.Estimate(i);
      TrackingState state;
      const SunEstimate t = tracking.Update({i, Eigen::Vector3d::Zero(), 0.1}, &state);
      EXPECT_EQ(t.status, e.status);
      if (e.status == EstimateStatus::kNoSun) continue;
      if (e.ok()) {
        ++ok;
        EXPECT_LE(e.residual, tolerance);
        EXPECT_EQ(e.residual, ModelResidual(sensor, i, e.sun_S));
        EXPECT_LE(ModelResidual(sensor, i, t.sun_S), tolerance);
        continue;
      }
      ASSERT_EQ(e.status, EstimateStatus::kInconsistent);
      ++inconsistent;
      EXPECT_GT(e.residual, tolerance);
      // No direction of the grid fits, and the best fit is about as good as the grid's best.
      const double grid = GridBestFit(sensor, i);
      EXPECT_GT(grid, tolerance) << i[0] << "," << i[1] << "," << i[2] << "," << i[3];
      EXPECT_LE(e.residual, grid + 0.01) << i[0] << "," << i[1] << "," << i[2] << "," << i[3];
      EXPECT_EQ(e.sun_S, Eigen::Vector3d::UnitX());
      EXPECT_FALSE(state.valid);
    }
  }
  EXPECT_GT(ok, 15);
  EXPECT_GT(inconsistent, 15);
}

TEST(ModelEstimatorTest, TheConsistencyToleranceMustBePositive) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  for (double bad : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(ModelEstimator(sensor, bad), ParameterError);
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

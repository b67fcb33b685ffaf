// Estimation from three cells (one face excluded, its current unknown) against independent
// truth: the Sun direction that made the readings, the four-cell call's own answer (which
// the excluded-face interface must give back bit for bit when no face is excluded), and a
// rate-driven path in closed form for the tracking estimator.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/consistency.h"
#include "heliotrope/estimation/model_estimator.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/estimation/tracking_estimator.h"
#include "heliotrope/estimation/wls_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::estimation {
namespace {

using sensor::MeasureCurrents;
using sensor::PyramidSensor;
using sensor::PyramidSensorParams;

std::vector<PyramidSensorParams> Sensors() {
  const auto p = [](double b, double am, double ep) {
    return PyramidSensorParams{DegToRad(b), DegToRad(am), DegToRad(ep), 1.0};
  };
  return {sensor::DefaultPyramidSensorParams(), p(60.0, 65.0, 80.0), p(67.8, 80.0, 88.0),
          p(55.0, 75.0, 85.0)};
}

// What the excluded cell reads: anything, a NaN included, since it is not to be read.
rc::Gen<double> AnyCurrent() {
  return rc::gen::oneOf(
      rc::gen::element(std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity(), -1.0, 0.0, 1.0, 7.5),
      testing::UniformReal(0.0, 1.0));
}

// The four estimators for the default sensor, built once.
const std::vector<std::unique_ptr<SunEstimator>>& DefaultEstimators() {
  static const auto* estimators = [] {
    const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
    auto* all = new std::vector<std::unique_ptr<SunEstimator>>;
    for (const std::string_view name : EstimatorNames())
      all->push_back(MakeEstimator(name, sensor));
    return all;
  }();
  return *estimators;
}

RC_GTEST_PROP(ThreeCellProperty, ModelFitsTheTruthOrHoldsItAmongItsCandidates, ()) {
  const auto sensors = Sensors();
  const PyramidSensor sensor(sensors[*rc::gen::inRange<std::size_t>(0, sensors.size())]);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, DegToRad(89.5));
  const int x = *rc::gen::inRange(0, 4);
  sensor::Currents i = MeasureCurrents(sensor, sun);
  i[static_cast<std::size_t>(x)] = *AnyCurrent();
  const ModelEstimator model(sensor);
  const SunEstimate e = model.Estimate(i, x);
  RC_ASSERT(e.sun_S.allFinite());
  RC_ASSERT(std::abs(e.sun_S.norm() - 1.0) < 1e-12);
  RC_ASSERT(std::isfinite(e.residual));
  if (e.status == EstimateStatus::kNoSun) {
    // The three used cells dark: the truth lights none of them.
    for (int n = 0; n < 4; ++n) RC_ASSERT(n == x || i[static_cast<std::size_t>(n)] == 0.0);
    return;
  }
  RC_ASSERT(e.ok());
  RC_ASSERT(e.residual <= model.consistency_tolerance());
  // Every answer it gives fits the three readings.
  RC_ASSERT(ModelResidual(sensor, i, e.sun_S, x) <= model.consistency_tolerance());
  // (an arc's ends come from a bisection, so they fit to the tolerance, not exactly)
  for (int k = 0; k < e.n_candidates; ++k)
    RC_ASSERT(ModelResidual(sensor, i, e.candidates[static_cast<std::size_t>(k)], x) <=
              model.consistency_tolerance());
  if (e.arc) {
    // The truth lies on the arc between its ends: no further from either than its length.
    RC_ASSERT(e.n_candidates == 2);
    for (int k = 0; k < 2; ++k)
      RC_ASSERT(AngleBetween(sun, e.candidates[static_cast<std::size_t>(k)]) <=
                e.arc_length_rad + 1e-6);
    return;
  }
  if (e.unique) {
    RC_ASSERT(AngleBetween(e.sun_S, sun) <= 6e-8);
    return;
  }
  double nearest = kPi;
  for (int k = 0; k < e.n_candidates; ++k)
    nearest = std::min(nearest, AngleBetween(e.candidates[static_cast<std::size_t>(k)], sun));
  RC_ASSERT(nearest <= 6e-8);
}

RC_GTEST_PROP(ThreeCellProperty, PaperAndWlsAreExactWhereTheThreeCellsAreLit, ()) {
  const auto sensors = Sensors();
  const PyramidSensor sensor(sensors[*rc::gen::inRange<std::size_t>(0, sensors.size())]);
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, DegToRad(89.5));
  const int x = *rc::gen::inRange(0, 4);
  sensor::Currents i = MeasureCurrents(sensor, sun);
  int lit = 0;
  for (int n = 0; n < 4; ++n) lit += n != x && i[static_cast<std::size_t>(n)] > 0.0;
  RC_PRE(lit == 3);
  i[static_cast<std::size_t>(x)] = *AnyCurrent();
  for (const SunEstimate& e :
       {PaperEstimator(sensor).Estimate(i, x), WlsEstimator(sensor).Estimate(i, x),
        TrackingEstimator(sensor).Estimate(i, x)}) {
    RC_ASSERT(e.ok());
    RC_ASSERT(e.lit == 3);
    RC_ASSERT(AngleBetween(e.sun_S, sun) < 1e-9);
  }
}

// No face excluded is the four-cell call, bit for bit, for every estimator and any currents.
RC_GTEST_PROP(ThreeCellProperty, NoFaceExcludedIsTheFourCellCallBitForBit, ()) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const bool from_model = *rc::gen::arbitrary<bool>();
  sensor::Currents i = MeasureCurrents(sensor, *testing::SunInBand(0.0, DegToRad(95.0)));
  for (double& c : i) c = from_model ? c + *testing::UniformReal(-0.05, 0.05) : *AnyCurrent();
  const int none = *rc::gen::element(-1, -7, 4, 100);
  for (const auto& est : DefaultEstimators()) {
    const SunEstimate a = est->Estimate(i), b = est->Estimate(i, none);
    EstimatorState sa, sb;
    const SunEstimate ua = est->Update({i, Eigen::Vector3d(0.01, 0, 0), 0.1}, &sa);
    const SunEstimate ub = est->Update({i, Eigen::Vector3d(0.01, 0, 0), 0.1, none}, &sb);
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{ua, ub}}) {
      RC_ASSERT(p.status == q.status);
      RC_ASSERT(p.sun_S == q.sun_S);
      RC_ASSERT(p.residual == q.residual || (std::isnan(p.residual) && std::isnan(q.residual)));
      RC_ASSERT(p.n_candidates == q.n_candidates);
      RC_ASSERT(p.unique == q.unique);
    }
  }
  const Eigen::Vector3d s = *testing::SunInBand(0.0, DegToRad(89.0));
  RC_ASSERT(ModelResidual(sensor, i, s, -1) == ModelResidual(sensor, i, s) ||
            std::isnan(ModelResidual(sensor, i, s)));
}

// Whatever the currents and the excluded face, every estimator gives a unit, finite answer.
RC_GTEST_PROP(ThreeCellProperty, NeverNaNWhateverTheCurrents, ()) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  sensor::Currents i;
  for (double& c : i)
    c = *rc::gen::oneOf(AnyCurrent(), rc::gen::just(0.0), testing::UniformReal(0.0, 0.02));
  const int x = *rc::gen::inRange(0, 4);
  for (const auto& est : DefaultEstimators()) {
    EstimatorState state;
    for (const SunEstimate& e :
         {est->Estimate(i, x), est->Update({i, Eigen::Vector3d(0.01, 0.02, 0), 0.1, x}, &state),
          est->Update({i, Eigen::Vector3d(0.01, 0.02, 0), 0.1, x}, &state)}) {
      RC_ASSERT(e.sun_S.allFinite());
      RC_ASSERT(std::abs(e.sun_S.norm() - 1.0) < 1e-12);
      RC_ASSERT(!std::isnan(e.residual));
      RC_ASSERT(e.lit >= 0 && e.lit <= 3);
      if (e.ok()) {
        const GuardedEstimate g = GuardEstimate(sensor, i, e, kDefaultConsistencyTolerance, x);
        RC_ASSERT(g.sun_S.allFinite());
      }
    }
  }
}

TEST(ThreeCellTest, TheExcludedCurrentIsNeverRead) {
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const ModelEstimator model(sensor);
  const Eigen::Vector3d sun = SunFromAngles(DegToRad(15.0), DegToRad(20.0));  // all four lit
  sensor::Currents i = MeasureCurrents(sensor, sun);
  ASSERT_GT(*std::min_element(i.begin(), i.end()), 0.0);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), -3.0, 10.0, 0.0}) {
    i[1] = bad;
    const SunEstimate e = model.Estimate(i, 1);
    ASSERT_TRUE(e.ok()) << bad;
    EXPECT_EQ(e.lit, 3);
    EXPECT_EQ(e.bad_face, -1);
    EXPECT_LT(AngleBetween(e.sun_S, sun), 1e-12);
    EXPECT_LT(ModelResidual(sensor, i, sun, 1), 1e-12);
    EXPECT_TRUE(ReproducesReadings(sensor, i, sun, 1e-9, 1));
  }
  // A bad current on a face that is used is still reported, naming that face.
  i[2] = -0.5;
  const SunEstimate bad = model.Estimate(i, 1);
  EXPECT_EQ(bad.status, EstimateStatus::kNegative);
  EXPECT_EQ(bad.bad_face, 2);
}

TEST(ThreeCellTest, ThreeDarkCellsAreNoSunEvenWithTheExcludedOneLit) {
  // The Sun at α = 80° in front of face 1 alone: the other three read 0.
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const sensor::Currents i = sensor::MeasureCurrentsAt(sensor, DegToRad(80.0), DegToRad(90.0));
  ASSERT_GT(i[0], 0.0);
  ASSERT_EQ(i[1] + i[2] + i[3], 0.0);
  EXPECT_EQ(ModelEstimator(sensor).Estimate(i, 0).status, EstimateStatus::kNoSun);
  EXPECT_TRUE(ModelEstimator(sensor).Estimate(i, 1).arc);
}

TEST(ThreeCellTest, TwoLitFacesOfThreeHoldTheTruthAmongTheirCandidates) {
  // α = 20°: all four lit, so any three are, and the answer is unique and exact. α = 66° on
  // the diagonal between faces 1 (+Z) and 3 (+Y), only those two lit: excluding face 2 (−Z)
  // or 4 (−Y), both dark, leaves two lit faces and one to keep dark.
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const ModelEstimator model(sensor);
  const Eigen::Vector3d all_lit = SunFromAngles(DegToRad(20.0), DegToRad(45.0));
  for (int x = 0; x < 4; ++x) {
    const SunEstimate u = model.Estimate(MeasureCurrents(sensor, all_lit), x);
    EXPECT_TRUE(u.unique);
    EXPECT_EQ(u.lit, 3);
    EXPECT_LT(AngleBetween(u.sun_S, all_lit), 1e-12);
  }
  const Eigen::Vector3d two = SunFromAngles(DegToRad(66.0), DegToRad(45.0));
  const sensor::Currents i = MeasureCurrents(sensor, two);
  ASSERT_EQ(ModelEstimator(sensor).Estimate(i).lit, 2);
  for (int x : {1, 3}) {
    const SunEstimate e = model.Estimate(i, x);
    ASSERT_TRUE(e.ok());
    double nearest = kPi;
    for (int k = 0; k < e.n_candidates; ++k)
      nearest = std::min(nearest, AngleBetween(e.candidates[static_cast<std::size_t>(k)], two));
    EXPECT_LT(nearest, 1e-9) << x;
  }
}

TEST(ThreeCellTest, OppositeLitFacesWithTheThirdDarkFixTheDirectionUpToAMirror) {
  // α = 30°, φ = 60°: faces 1 (+Z), 2 (−Z) and 3 (+Y) lit, 4 (−Y) dark?  At 30° all four are
  // lit with the default sensor; take α = 74° on φ = 0° (face 3's azimuth) moved a little
  // towards +Z: faces 1, 2 (dim) and 3 lit, face 4 dark. Excluding face 3 leaves 1 and 2 lit,
  // 4 dark: X and Z from the pair, Y = ±, of which only +Y keeps face 4 dark.
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const ModelEstimator model(sensor);
  for (double alpha_deg : {20.0, 40.0, 55.0, 72.0}) {
    const Eigen::Vector3d sun = SunFromAngles(DegToRad(alpha_deg), DegToRad(10.0));
    const sensor::Currents i = MeasureCurrents(sensor, sun);
    if (!(i[0] > 0.0 && i[1] > 0.0 && i[2] > 0.0 && i[3] == 0.0)) continue;
    const SunEstimate e = model.Estimate(i, 2);
    ASSERT_TRUE(e.ok());
    EXPECT_EQ(e.lit, 2);
    double nearest = kPi;
    for (int k = 0; k < e.n_candidates; ++k)
      nearest = std::min(nearest, AngleBetween(e.candidates[static_cast<std::size_t>(k)], sun));
    EXPECT_LT(nearest, 1e-9) << alpha_deg;
  }
}

TEST(ThreeCellTest, ValidateExcludedFaceNamesTheValueAndTheAllowedOnes) {
  for (int ok : {-1, 0, 1, 2, 3}) EXPECT_NO_THROW(ValidateExcludedFace(ok));
  try {
    ValidateExcludedFace(4);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("excluded_face"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("4"), std::string::npos) << e.what();
  }
}

// The Sun in S for the body turning at a constant w_S: s0 rotated by −|w_S| t about w_S.
Eigen::Vector3d SunAt(const Eigen::Vector3d& s0, const Eigen::Vector3d& w_S, double t_s) {
  return Eigen::AngleAxisd(-w_S.norm() * t_s, w_S.normalized()) * s0;
}

class TrackingThreeCellTest : public ::testing::TestWithParam<int> {};

TEST_P(TrackingThreeCellTest, FollowsTheTrueSunThroughEveryBandWithOneCellExcluded) {
  // The cone of tracking_estimator_test (α from 15° to 85° in front of face 1, and back),
  // turned so that it passes in front of the excluded face too; the excluded cell reads
  // nonsense all along, and is excluded only from a third of the way on (a cell found bad).
  const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const TrackingEstimator tracking(sensor);
  const int x = GetParam();
  const double phi = Azimuth(sensor.normals()[static_cast<std::size_t>(x)]) + DegToRad(60.0);
  const Eigen::Vector3d s0 = SunFromAngles(DegToRad(15.0), phi);
  const Eigen::Vector3d w_S = DegToRad(1.0) * SunFromAngles(DegToRad(50.0), phi);
  EstimatorState state;
  double worst_rad = 0.0;
  for (int k = 0; k <= 3600; ++k) {
    const Eigen::Vector3d truth = SunAt(s0, w_S, k * 0.1);
    sensor::Currents i = MeasureCurrents(sensor, truth);
    const int excluded = k >= 1200 ? x : -1;
    if (excluded >= 0) i[static_cast<std::size_t>(x)] = 0.37;  // stuck
    const SunEstimate e = tracking.Update({i, w_S, 0.1, excluded}, &state);
    ASSERT_TRUE(e.ok()) << "cycle " << k;
    worst_rad = std::max(worst_rad, AngleBetween(e.sun_S, truth));
  }
  EXPECT_LT(worst_rad, 1e-6);
  EXPECT_EQ(state.resets, 1);
}

INSTANTIATE_TEST_SUITE_P(EachFace, TrackingThreeCellTest, ::testing::Values(0, 1, 2, 3));

}  // namespace
}  // namespace heliotrope::estimation

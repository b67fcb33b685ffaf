// The fits of heliotrope/study/paper_fit.h: each recovers a value planted in it, chooses the
// best of what it flew, and does not depend on the thread count.

#include "heliotrope/study/paper_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::study {
namespace {

constexpr BandGrid kCoarseBand{0.05, 0.5};

ErrorMapRow RowAt(double alpha_deg, double alpha_err_deg, double phi_err_deg) {
  ErrorMapRow row{};
  row.alpha_deg = alpha_deg;
  row.max_alpha_err = DegToRad(alpha_err_deg);
  row.max_phi_err = DegToRad(phi_err_deg);
  row.phi_at_alpha_err_deg = 45.0;
  row.phi_at_phi_err_deg = 90.0;
  return row;
}

TEST(PeaksInBand, TakesOnlyTheRowsFromAlphaMToFourDegreesAbove) {
  const std::vector<ErrorMapRow> rows = {RowAt(69.9, 80.0, 80.0), RowAt(70.0, 1.0, 7.0),
                                         RowAt(72.0, 5.0, 2.0), RowAt(74.0, 3.0, 1.0),
                                         RowAt(74.1, 90.0, 90.0)};
  const BandPeaks band = PeaksInBand(rows, 70.0);
  EXPECT_EQ(band.rows_in_band, 3);
  EXPECT_DOUBLE_EQ(RadToDeg(band.alpha_err.value), 5.0);
  EXPECT_DOUBLE_EQ(band.alpha_err.alpha_deg, 72.0);
  EXPECT_DOUBLE_EQ(RadToDeg(band.phi_err.value), 7.0);
  EXPECT_DOUBLE_EQ(band.phi_err.alpha_deg, 70.0);
  EXPECT_EQ(PeaksInBand(rows, 80.0).rows_in_band, 0);
}

TEST(PaperBandPeaks, AreTheBandOfTheFullErrorMap) {
  sensor::PyramidSensorParams p = sensor::DefaultPyramidSensorParams();
  p.alpha_m = DegToRad(71.0);
  const sensor::PyramidSensor sensor(p);
  const estimation::PaperEstimator paper(sensor);
  ErrorMapGrid map;
  map.alpha_step_deg = 0.05;
  map.phi_step_deg = 0.5;
  const BandPeaks from_map = PeaksInBand(ComputeErrorMap(sensor, paper, map, 2), 71.0);
  const BandPeaks band = PaperBandPeaks(p, kCoarseBand, 2);
  EXPECT_EQ(band.rows_in_band, 81);
  EXPECT_EQ(from_map.rows_in_band, 81);
  EXPECT_NEAR(band.alpha_err.value, from_map.alpha_err.value, 1e-12);
  EXPECT_NEAR(band.phi_err.value, from_map.phi_err.value, 1e-12);
}

TEST(PaperBandPeaks, RefuseAStepThatDoesNotEndTheGridOnTheBandsTop) {
  const auto p = sensor::DefaultPyramidSensorParams();
  for (const double step : {3.0, 0.3, 0.0, -1.0}) {
    try {
      PaperBandPeaks(p, {step, 1.0}, 1);
      ADD_FAILURE() << step;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), "alpha_step_deg") << step;
    }
  }
  EXPECT_EQ(PaperBandPeaks(p, {0.25, 1.0}, 1).rows_in_band, 17);
}

TEST(FitAlphaM, FindsThePlantedAlphaM) {
  sensor::PyramidSensorParams p = sensor::DefaultPyramidSensorParams();
  for (const double planted_deg : {66.0, 71.3, 78.0}) {
    p.alpha_m = DegToRad(planted_deg);
    const double target = PaperBandPeaks(p, kCoarseBand, 2).alpha_err.value;
    p.alpha_m = DegToRad(70.0);  // the fit must not start from the answer
    const AlphaMFit fit = FitAlphaM(p, target, kCoarseBand, 2);
    EXPECT_NEAR(fit.alpha_m_deg, planted_deg, 2e-3) << planted_deg;
    EXPECT_NEAR(fit.peaks.alpha_err.value, target, DegToRad(0.01));
    EXPECT_GT(fit.alpha_err_per_deg, 0.0);  // the band peak grows with alpha_M
    EXPECT_NEAR(fit.alpha_gr_deg, 60.0, 1e-9);
    EXPECT_NEAR(fit.eps_min_deg, RadToDeg(sensor::MinEpsPrWithoutSingleFace(p.beta)), 1e-12);
    EXPECT_LE(fit.eps_alpha_err_min_deg, RadToDeg(target) + 0.01);
    EXPECT_GE(fit.eps_alpha_err_max_deg, RadToDeg(target) - 0.01);
  }
}

TEST(FitAlphaM, RefusesATargetNoAlphaMReaches) {
  const auto p = sensor::DefaultPyramidSensorParams();
  for (const double target : {DegToRad(0.001), DegToRad(170.0), std::nan("")}) {
    try {
      FitAlphaM(p, target, kCoarseBand, 1);
      ADD_FAILURE() << target;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), "target_alpha_err_rad");
    }
  }
  EXPECT_THROW(FitAlphaM(p, DegToRad(57.0), kCoarseBand, 0), ParameterError);
}

TEST(TurnMisfit, IsTheLargerMissInUnitsOfTwoDegreesAndInfiniteForAFailure) {
  EXPECT_DOUBLE_EQ(TurnMisfit({true, 58.0, 9.0, 100.0}, 57.0, 12.0), 1.5);
  EXPECT_DOUBLE_EQ(TurnMisfit({true, 57.0, 12.0, 100.0}, 57.0, 12.0), 0.0);
  EXPECT_TRUE(std::isinf(TurnMisfit({false, 57.0, 12.0, 0.0}, 57.0, 12.0)));
}

TurnFitGrid SmallGrid() {
  TurnFitGrid grid;
  grid.alpha_min_deg = 74.0;
  grid.alpha_max_deg = 79.0;
  grid.coarse_phi_step_deg = 30.0;
  grid.fine_step_deg = 1.0;
  return grid;
}

TEST(FitTestTurn, ReturnsTheBestStartItFlewWhateverTheThreads) {
  sim::Scenario base;
  base.sensor.alpha_m = DegToRad(72.13);
  const TurnFitGrid grid = SmallGrid();
  const TurnFit one = FitTestTurn(base, 57.0, 12.0, grid, 1);
  const TurnFit two = FitTestTurn(base, 57.0, 12.0, grid, 2);
  EXPECT_EQ(one.alpha0_deg, two.alpha0_deg);
  EXPECT_EQ(one.phi0_deg, two.phi0_deg);
  EXPECT_EQ(one.figures.alpha_err_deg, two.figures.alpha_err_deg);
  // Its figures are those of the start flown again, and no coarse start does better.
  const TurnFigures again = FlyPaperTurn(base, one.alpha0_deg, one.phi0_deg);
  EXPECT_TRUE(again.success);
  EXPECT_EQ(again.alpha_err_deg, one.figures.alpha_err_deg);
  EXPECT_EQ(again.phi_err_deg, one.figures.phi_err_deg);
  EXPECT_DOUBLE_EQ(one.misfit, TurnMisfit(again, 57.0, 12.0));
  for (double a = grid.alpha_min_deg; a < grid.alpha_max_deg; a += grid.coarse_alpha_step_deg) {
    for (double p = 0.0; p < 360.0; p += grid.coarse_phi_step_deg) {
      EXPECT_GE(TurnMisfit(FlyPaperTurn(base, a, p), 57.0, 12.0), one.misfit) << a << " " << p;
    }
  }
  // The coarse grid, eight cells (each its coarse start and alpha0 +-1, phi0 +-30 in 1 deg
  // steps, alpha0 kept in [74, 79)), the four sharpness turns.
  EXPECT_GE(one.runs, 5 * 12 + 8 * (1 + 60) + 4);
  EXPECT_LE(one.runs, 5 * 12 + 8 * (1 + 2 * 60) + 4);
  ASSERT_TRUE(one.alpha_err_per_alpha0.has_value());
  EXPECT_LT(one.misfit, 1.0);  // the paper's figures are reachable on this grid
}

TEST(FitTestTurn, FliesThePapersRecoveryFromTheGivenStart) {
  sim::Scenario base;
  const sim::Scenario s = PaperTurnScenario(base, 76.3, 306.0);
  EXPECT_EQ(s.estimator_name, "paper");
  const Eigen::Vector3d sun_S = s.sensor_mount.R_BS.transpose() * (s.q_NB.conjugate() * s.sun_N);
  EXPECT_NEAR(RadToDeg(OffBoresightAngle(sun_S)), 76.3, 1e-9);
  EXPECT_NEAR(RadToDeg(Azimuth(sun_S)), 306.0, 1e-9);
  EXPECT_EQ(s.w_NB_B, base.w_NB_B);
}

TEST(FitTestTurn, RefusesABadGrid) {
  sim::Scenario base;
  TurnFitGrid grid = SmallGrid();
  grid.alpha_max_deg = 91.0;
  EXPECT_THROW(FitTestTurn(base, 57.0, 12.0, grid, 1), ParameterError);
  grid = SmallGrid();
  grid.fine_step_deg = 0.0;
  EXPECT_THROW(FitTestTurn(base, 57.0, 12.0, grid, 1), ParameterError);
  EXPECT_THROW(FitTestTurn(base, 57.0, 12.0, SmallGrid(), 0), ParameterError);
  // Grids that would fly more than 200,000 turns, coarse or in one refined cell.
  grid = SmallGrid();
  grid.coarse_alpha_step_deg = 1e-4;  // 50,000 x 12 starts
  EXPECT_THROW(FitTestTurn(base, 57.0, 12.0, grid, 1), ParameterError);
  grid = SmallGrid();
  grid.fine_step_deg = 0.01;
  EXPECT_THROW(FitTestTurn(base, 57.0, 12.0, grid, 1), ParameterError);
}

}  // namespace
}  // namespace heliotrope::study

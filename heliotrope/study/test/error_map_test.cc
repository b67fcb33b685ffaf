#include "heliotrope/study/error_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::study {
namespace {

// The errors computed the plain way, one atan2 per quantity per point: the independent
// truth for ComputeErrorMap's monotone shortcuts.
ErrorMapRow BruteForceRow(const sensor::PyramidSensor& sensor,
                          const estimation::SunEstimator& estimator, double alpha_deg,
                          double phi_step_deg) {
  ErrorMapRow row{};
  row.alpha_deg = alpha_deg;
  row.lit_min = 4;
  const double alpha = DegToRad(alpha_deg);
  for (int j = 0; j * phi_step_deg < 360.0 - 1e-9; ++j) {
    const double phi = DegToRad(j * phi_step_deg);
    const Eigen::Vector3d sun = SunFromAngles(alpha, phi);
    const estimation::SunEstimate e = estimator.Estimate(sensor::MeasureCurrents(sensor, sun));
    const int lit = e.ok() ? e.lit : 0;
    row.lit_min = std::min(row.lit_min, lit);
    row.lit_max = std::max(row.lit_max, lit);
    if (!e.ok()) continue;
    row.max_alpha_err = std::max(row.max_alpha_err, std::abs(e.alpha() - alpha));
    if (alpha > 0.0) {
      row.max_phi_err = std::max(row.max_phi_err, std::abs(WrapPi(e.phi() - phi)));
    }
    row.max_angle_err = std::max(row.max_angle_err, AngleBetween(e.sun_S, sun));
  }
  return row;
}

TEST(ErrorMapTest, MatchesTheBruteForceComputation) {
  for (const sensor::PyramidSensorParams& params :
       {sensor::DefaultPyramidSensorParams(),
        sensor::PyramidSensorParams{DegToRad(50.0), DegToRad(55.0), DegToRad(70.0), 2.0}}) {
    const sensor::PyramidSensor sensor(params);
    const estimation::PaperEstimator estimator(sensor);
    const ErrorMapGrid grid{
        .alpha_min_deg = 0.0, .alpha_max_deg = 90.0, .alpha_step_deg = 0.7, .phi_step_deg = 0.9};
    const auto rows = ComputeErrorMap(sensor, estimator, grid, 2);
    ASSERT_EQ(rows.size(), 129u);  // 0, 0.7, …, 89.6
    for (const ErrorMapRow& row : rows) {
      const ErrorMapRow truth = BruteForceRow(sensor, estimator, row.alpha_deg, grid.phi_step_deg);
      EXPECT_NEAR(row.max_alpha_err, truth.max_alpha_err, 1e-12) << row.alpha_deg;
      EXPECT_NEAR(row.max_phi_err, truth.max_phi_err, 1e-12) << row.alpha_deg;
      EXPECT_NEAR(row.max_angle_err, truth.max_angle_err, 1e-12) << row.alpha_deg;
      EXPECT_EQ(row.lit_min, truth.lit_min) << row.alpha_deg;
      EXPECT_EQ(row.lit_max, truth.lit_max) << row.alpha_deg;
    }
  }
}

TEST(ErrorMapTest, PeakLocationsPointAtTheirErrors) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::PaperEstimator estimator(sensor);
  const auto rows = ComputeErrorMap(sensor, estimator,
                                    ErrorMapGrid{.alpha_step_deg = 0.5, .phi_step_deg = 0.5}, 1);
  for (const ErrorMapRow& row : rows) {
    const auto err_at = [&](double phi_deg) {
      const Eigen::Vector3d sun = SunFromAngles(DegToRad(row.alpha_deg), DegToRad(phi_deg));
      return estimator.Estimate(sensor::MeasureCurrents(sensor, sun));
    };
    const Eigen::Vector3d at_angle =
        SunFromAngles(DegToRad(row.alpha_deg), DegToRad(row.phi_at_angle_err_deg));
    EXPECT_NEAR(AngleBetween(err_at(row.phi_at_angle_err_deg).sun_S, at_angle), row.max_angle_err,
                1e-12);
    EXPECT_NEAR(std::abs(err_at(row.phi_at_alpha_err_deg).alpha() - DegToRad(row.alpha_deg)),
                row.max_alpha_err, 1e-12);
  }
}

TEST(ErrorMapTest, ResultDoesNotDependOnThreads) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::PaperEstimator estimator(sensor);
  const ErrorMapGrid grid{.alpha_step_deg = 0.3, .phi_step_deg = 0.3};
  const auto one = ComputeErrorMap(sensor, estimator, grid, 1);
  const auto three = ComputeErrorMap(sensor, estimator, grid, 3);
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].max_angle_err, three[k].max_angle_err);
    EXPECT_EQ(one[k].max_alpha_err, three[k].max_alpha_err);
    EXPECT_EQ(one[k].max_phi_err, three[k].max_phi_err);
  }
}

TEST(ErrorMapTest, DefaultSensorIsExactUpToAlphaGrAndNotBeyond) {
  // Figs. 6-7: zero error for α ≤ α_gr = 60°, errors from the first step above it.
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::PaperEstimator estimator(sensor);
  const auto rows = ComputeErrorMap(
      sensor, estimator,
      ErrorMapGrid{.alpha_min_deg = 50.0, .alpha_step_deg = 0.1, .phi_step_deg = 0.1}, 2);
  const ErrorMapSummary summary = SummarizeErrorMap(rows);
  ASSERT_TRUE(summary.largest_exact_alpha_deg.has_value());
  EXPECT_EQ(*summary.largest_exact_alpha_deg, 60.0);
  EXPECT_GT(rows[101].max_angle_err, DegToRad(0.1));  // α = 60.1°
  EXPECT_NEAR(summary.angle_err.phi_deg - 45.0,
              90.0 * std::round((summary.angle_err.phi_deg - 45.0) / 90.0), 1e-9)
      << "the largest error lies on a diagonal azimuth";
  // The shaded band above α_M holds the large errors, tens of degrees as in the paper.
  EXPECT_GT(summary.alpha_err.alpha_deg, RadToDeg(sensor.params().alpha_m));
  EXPECT_GT(RadToDeg(summary.alpha_err.value), 40.0);
}

TEST(ErrorMapTest, GridAndThreadsAreValidated) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::PaperEstimator estimator(sensor);
  const auto bad = [&](ErrorMapGrid grid, int threads, const char* field) {
    try {
      ComputeErrorMap(sensor, estimator, grid, threads);
      ADD_FAILURE() << "accepted " << field;
    } catch (const ParameterError& error) {
      EXPECT_EQ(error.field(), field);
    }
  };
  bad({.alpha_min_deg = 80.0, .alpha_max_deg = 70.0}, 1, "alpha_min_deg");
  bad({.alpha_max_deg = 91.0}, 1, "alpha_max_deg");
  bad({.alpha_step_deg = 0.0}, 1, "alpha_step_deg");
  bad({.phi_step_deg = std::nan("")}, 1, "phi_step_deg");
  bad({.phi_step_deg = 400.0}, 1, "phi_step_deg");
  bad({}, 0, "threads");
}

TEST(ErrorMapTest, SmallEpsPrLeavesDarkPointsCountedAsZeroLit) {
  const sensor::PyramidSensor sensor(
      sensor::PyramidSensorParams{DegToRad(67.8), DegToRad(70.0), DegToRad(15.0), 1.0});
  const estimation::PaperEstimator estimator(sensor);
  const auto rows = ComputeErrorMap(
      sensor, estimator,
      ErrorMapGrid{.alpha_min_deg = 0.0, .alpha_step_deg = 5.0, .phi_step_deg = 5.0}, 1);
  EXPECT_EQ(rows.front().lit_max, 0);  // at the boresight every face sees the Sun at 67.8°
  for (const ErrorMapRow& row : rows) {
    EXPECT_TRUE(std::isfinite(row.max_angle_err));
  }
}

}  // namespace
}  // namespace heliotrope::study

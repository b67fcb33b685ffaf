#include "heliotrope/study/paper_readings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::study {
namespace {

using estimation::PaperEstimator;
using estimation::PaperRule;
using estimation::TwoFaceRoot;

const sensor::PyramidSensor& DefaultSensor() {
  static const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  return sensor;
}

void ExpectSameRows(const std::vector<ErrorMapRow>& a, const std::vector<ErrorMapRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].alpha_deg, b[k].alpha_deg);
    EXPECT_EQ(a[k].max_alpha_err, b[k].max_alpha_err) << a[k].alpha_deg;
    EXPECT_EQ(a[k].max_phi_err, b[k].max_phi_err) << a[k].alpha_deg;
    EXPECT_EQ(a[k].max_angle_err, b[k].max_angle_err) << a[k].alpha_deg;
    EXPECT_EQ(a[k].phi_at_alpha_err_deg, b[k].phi_at_alpha_err_deg) << a[k].alpha_deg;
    EXPECT_EQ(a[k].phi_at_phi_err_deg, b[k].phi_at_phi_err_deg) << a[k].alpha_deg;
    EXPECT_EQ(a[k].lit_min, b[k].lit_min);
    EXPECT_EQ(a[k].lit_max, b[k].lit_max);
  }
}

// Independent truth: the existing error map (rows over φ at each α, no sweep, its own error
// arithmetic) of the paper's estimator with the default rule.
TEST(PaperReadingsTest, AsSpecifiedIsTheErrorMapOfThePaperEstimator) {
  const ReadingsGrid grid{50.0, 0.5, 3.0};
  const auto readings = ExploreReadings(DefaultSensor(), grid, 2);
  ASSERT_EQ(readings.front().name, "as specified");
  const PaperEstimator paper(DefaultSensor());
  const auto map = ComputeErrorMap(DefaultSensor(), paper, {50.0, 90.0, 0.5, 3.0}, 2);
  const auto& rows = readings.front().rows;
  ASSERT_EQ(rows.size(), map.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].alpha_deg, map[k].alpha_deg);
    EXPECT_NEAR(rows[k].max_alpha_err, map[k].max_alpha_err, 1e-12) << rows[k].alpha_deg;
    EXPECT_NEAR(rows[k].max_phi_err, map[k].max_phi_err, 1e-12) << rows[k].alpha_deg;
    EXPECT_NEAR(rows[k].max_angle_err, map[k].max_angle_err, 1e-7) << rows[k].alpha_deg;
    EXPECT_EQ(rows[k].lit_min, map[k].lit_min);
    EXPECT_EQ(rows[k].lit_max, map[k].lit_max);
  }
  const ErrorMapSummary summary = SummarizeErrorMap(map);
  EXPECT_EQ(readings.front().exact_up_to_deg, summary.largest_exact_alpha_deg);
  EXPECT_NEAR(readings.front().map_alpha_err.value, summary.alpha_err.value, 1e-12);
}

TEST(PaperReadingsTest, TheResultDoesNotDependOnTheThreadCount) {
  const ReadingsGrid grid{40.0, 1.0, 5.0};
  const PaperEstimator continuity(DefaultSensor(), PaperRule{TwoFaceRoot::kNearestPrevious, true});
  for (ErrorMeasure measure :
       {ErrorMeasure::kLargestModulus, ErrorMeasure::kModulusOfLargestSigned}) {
    const auto one = ComputeSweptErrorMap(DefaultSensor(), continuity, grid, measure, 1);
    ExpectSameRows(one, ComputeSweptErrorMap(DefaultSensor(), continuity, grid, measure, 2));
    ExpectSameRows(one, ComputeSweptErrorMap(DefaultSensor(), continuity, grid, measure, 5));
  }
  const auto a = ExploreReadings(DefaultSensor(), grid, 1);
  const auto b = ExploreReadings(DefaultSensor(), grid, 3);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t r = 0; r < a.size(); ++r) {
    EXPECT_EQ(a[r].name, b[r].name);
    ExpectSameRows(a[r].rows, b[r].rows);
  }
}

TEST(PaperReadingsTest, TheCutMapEndsAtTheBandsTop) {
  const sensor::PyramidSensor& sensor = DefaultSensor();
  const double alpha_m_deg = RadToDeg(sensor.params().alpha_m);
  const auto readings = ExploreReadings(sensor, {60.0, 0.25, 10.0}, 2);
  const ReadingResult& cut = readings.back();
  ASSERT_EQ(cut.name, "map cut at alpha_M + 4 deg");
  ASSERT_FALSE(cut.rows.empty());
  EXPECT_NEAR(cut.rows.back().alpha_deg, alpha_m_deg + kPaperBandWidthDeg, 1e-9);
  EXPECT_EQ(cut.rows_above_band, 0);
  EXPECT_EQ(cut.above_alpha_err_rad, 0.0);
  EXPECT_EQ(cut.above_phi_err_rad, 0.0);
  // The full map it is cut from goes on above the band.
  EXPECT_GT(readings.front().rows_above_band, 0);
  EXPECT_GT(readings.front().above_alpha_err_rad, 0.0);
}

// On the azimuths 0°, 45°, … (φ step 45°) the far root is exact between α_gr and α_M: on the
// diagonals the Sun is past the plane of the two lit normals (the near root is its mirror),
// on the face azimuths three faces are lit up to 76.7° > α_M (default ε_PR), exact.
TEST(PaperReadingsTest, OtherRootIsExactOnTheDiagonalsBetweenAlphaGrAndAlphaM) {
  const sensor::PyramidSensor& sensor = DefaultSensor();
  const auto readings = ExploreReadings(sensor, {40.0, 0.25, 45.0}, 2);
  const ReadingResult& other = readings[1];
  ASSERT_EQ(other.name, "other root");
  const double alpha_gr_deg = RadToDeg(sensor::AlphaGr(sensor.params().beta));
  const double alpha_m_deg = RadToDeg(sensor.params().alpha_m);
  int checked = 0;
  for (const ErrorMapRow& row : other.rows) {
    if (row.alpha_deg > alpha_gr_deg && row.alpha_deg <= alpha_m_deg) {
      EXPECT_LE(row.max_angle_err, 1e-9) << row.alpha_deg;
      ++checked;
    }
    if (row.alpha_deg > alpha_gr_deg + 1.0 && row.alpha_deg <= alpha_m_deg) {
      EXPECT_GT(readings[0].rows[static_cast<std::size_t>(&row - other.rows.data())].max_angle_err,
                DegToRad(1.0));  // the specified rule is wrong there
    }
    if (row.alpha_deg < alpha_gr_deg - 1.0) {
      EXPECT_NEAR(row.max_alpha_err, 2.0 * DegToRad(alpha_gr_deg - row.alpha_deg), 1e-9);
    }
  }
  EXPECT_EQ(checked, 40);
}

// |max over φ of a signed difference| never exceeds the largest modulus; on a single
// azimuth (φ step 360°) the two are the same number. The far root below α_gr recovers the
// mirror, α_rec = 2 α_gr − α > α, where the other azimuths are exact: there the largest signed
// difference α_true − α_rec is 0 while the largest modulus is not.
TEST(PaperReadingsTest, SignedMeasureIsBoundedByTheModulusAndEqualOnOneAzimuth) {
  const PaperEstimator paper(DefaultSensor(), PaperRule{TwoFaceRoot::kFarFromBoresight, false});
  const ReadingsGrid grid{40.0, 0.5, 5.0};
  const auto modulus =
      ComputeSweptErrorMap(DefaultSensor(), paper, grid, ErrorMeasure::kLargestModulus, 2);
  const auto signed_rows =
      ComputeSweptErrorMap(DefaultSensor(), paper, grid, ErrorMeasure::kModulusOfLargestSigned, 2);
  ASSERT_EQ(modulus.size(), signed_rows.size());
  bool some_smaller = false;
  for (std::size_t k = 0; k < modulus.size(); ++k) {
    EXPECT_LE(signed_rows[k].max_alpha_err, modulus[k].max_alpha_err);
    EXPECT_LE(signed_rows[k].max_phi_err, modulus[k].max_phi_err);
    EXPECT_EQ(signed_rows[k].max_angle_err, modulus[k].max_angle_err);
    some_smaller = some_smaller || signed_rows[k].max_alpha_err < modulus[k].max_alpha_err - 1e-6;
  }
  EXPECT_TRUE(some_smaller);  // the measure makes a difference somewhere
  const ReadingsGrid one{55.0, 0.5, 360.0};
  ExpectSameRows(
      ComputeSweptErrorMap(DefaultSensor(), paper, one, ErrorMeasure::kLargestModulus, 1),
      ComputeSweptErrorMap(DefaultSensor(), paper, one, ErrorMeasure::kModulusOfLargestSigned, 1));
}

TEST(PaperReadingsTest, SummaryPlacesThePeaksAgainstTheBand) {
  auto row = [](double alpha_deg, double err_deg) {
    ErrorMapRow r{};
    r.alpha_deg = alpha_deg;
    r.max_alpha_err = r.max_phi_err = r.max_angle_err = DegToRad(err_deg);
    return r;
  };
  const auto in = SummarizeReading("in", {row(60, 0), row(71, 10), row(72, 30), row(75, 5)}, 70.0);
  EXPECT_TRUE(in.peaks_in_band);
  EXPECT_EQ(in.exact_up_to_deg, 60.0);
  EXPECT_NEAR(in.above_alpha_err_rad, DegToRad(5.0), 1e-15);
  EXPECT_EQ(in.rows_above_band, 1);
  const auto out = SummarizeReading("out", {row(60, 0), row(72, 30), row(80, 31)}, 70.0);
  EXPECT_FALSE(out.peaks_in_band);
  EXPECT_EQ(out.map_alpha_err.alpha_deg, 80.0);
  EXPECT_NEAR(out.band.alpha_err.value, DegToRad(30.0), 1e-15);
}

TEST(PaperReadingsTest, BadGridOrThreadsNameTheField) {
  const PaperEstimator paper(DefaultSensor());
  const auto field = [&](const ReadingsGrid& grid, int threads) {
    try {
      ComputeSweptErrorMap(DefaultSensor(), paper, grid, ErrorMeasure::kLargestModulus, threads);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("none");
  };
  EXPECT_EQ(field({-1.0, 0.1, 0.1}, 1), "alpha_min_deg");
  EXPECT_EQ(field({90.0, 0.1, 0.1}, 1), "alpha_min_deg");
  EXPECT_EQ(field({std::nan(""), 0.1, 0.1}, 1), "alpha_min_deg");
  EXPECT_EQ(field({0.0, 0.0, 0.1}, 1), "alpha_step_deg");
  EXPECT_EQ(field({0.0, 0.1, 361.0}, 1), "phi_step_deg");
  EXPECT_EQ(field({0.0, 0.1, 0.1}, 0), "threads");
  EXPECT_THROW(ExploreReadings(DefaultSensor(), {0.0, 0.1, 0.0}, 1), ParameterError);
}

}  // namespace
}  // namespace heliotrope::study

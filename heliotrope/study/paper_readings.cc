#include "heliotrope/study/paper_readings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "heliotrope/core/parallel.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/grid.h"

namespace heliotrope::study {
namespace {

constexpr long kBlocks = 64;  // fixed azimuth blocks: the merge order is the grid's

// The largest value seen and the azimuth index where; a later index wins only if larger, so
// merging blocks in order gives the serial answer.
struct Peak {
  double value = -std::numeric_limits<double>::infinity();
  long j = -1;
  void Take(double v, long at) {
    if (v > value) value = v, j = at;
  }
  void Merge(const Peak& other) {
    if (other.value > value) *this = other;
  }
};

struct RowPeaks {
  Peak alpha, phi, angle;
  int lit_min = 4, lit_max = 0;
  void Merge(const RowPeaks& o) {
    alpha.Merge(o.alpha), phi.Merge(o.phi), angle.Merge(o.angle);
    lit_min = std::min(lit_min, o.lit_min), lit_max = std::max(lit_max, o.lit_max);
  }
};

struct Sweep {
  const sensor::PyramidSensor& sensor;
  const estimation::SunEstimator& estimator;
  const ReadingsGrid& grid;
  ErrorMeasure measure;
  long n_alpha;
};

// φ_true − φ_rec wrapped to (−π, π], for the Sun at azimuth (c, s) = (cos φ, sin φ); a
// recovered vector on the boresight has φ_rec = 0 (the atan2 convention), as in ComputeErrorMap.
double SignedAzimuthError(double c, double s, const Eigen::Vector3d& rec) {
  const bool on_axis = rec.y() == 0.0 && rec.z() == 0.0;
  const double y = on_axis ? 1.0 : rec.y();
  const double z = on_axis ? 0.0 : rec.z();
  return std::atan2(-(c * z - s * y), c * y + s * z);
}

// One azimuth, α ascending, one state: its errors into the block's rows.
void SweepAzimuth(const Sweep& sweep, long j, std::vector<RowPeaks>* rows) {
  const double phi = DegToRad(GridPoint(0.0, j, sweep.grid.phi_step_deg));
  const double c = std::cos(phi), s = std::sin(phi);
  const bool is_signed = sweep.measure == ErrorMeasure::kModulusOfLargestSigned;
  estimation::EstimatorState state;
  estimation::Reading reading;
  reading.dt_s = sweep.grid.alpha_step_deg;  // a sweep at 1°/s
  for (long k = 0; k < sweep.n_alpha; ++k) {
    const double alpha =
        DegToRad(GridPoint(sweep.grid.alpha_min_deg, k, sweep.grid.alpha_step_deg));
    const double cos_alpha = std::cos(alpha), sin_alpha = std::sin(alpha);
    const Eigen::Vector3d sun(cos_alpha, sin_alpha * c, sin_alpha * s);
    reading.currents = sensor::MeasureCurrentsWithIllumination(
        sweep.sensor, sun, sweep.sensor.IlluminationFromCosAlpha(cos_alpha));
    const estimation::SunEstimate estimate = sweep.estimator.Update(reading, &state);
    RowPeaks& row = (*rows)[static_cast<std::size_t>(k)];
    const int lit = estimate.ok() ? estimate.lit : 0;
    row.lit_min = std::min(row.lit_min, lit), row.lit_max = std::max(row.lit_max, lit);
    if (!estimate.ok()) continue;
    const Eigen::Vector3d& rec = estimate.sun_S;
    const double d_alpha = alpha - OffBoresightAngle(rec);
    row.alpha.Take(is_signed ? d_alpha : std::abs(d_alpha), j);
    row.angle.Take(AngleBetween(rec, sun), j);
    if (sin_alpha > 0.0) {
      const double d_phi = SignedAzimuthError(c, s, rec);
      row.phi.Take(is_signed ? d_phi : std::abs(d_phi), j);
    }
  }
}

ErrorMapRow ToRow(const RowPeaks& peaks, double alpha_deg, double phi_step_deg) {
  const auto value = [](const Peak& p) { return p.j < 0 ? 0.0 : std::abs(p.value); };
  const auto where = [&](const Peak& p) {
    return p.j < 0 ? 0.0 : GridPoint(0.0, p.j, phi_step_deg);
  };
  ErrorMapRow row{};
  row.alpha_deg = alpha_deg;
  row.max_alpha_err = value(peaks.alpha);
  row.max_phi_err = value(peaks.phi);
  row.max_angle_err = value(peaks.angle);
  row.phi_at_alpha_err_deg = where(peaks.alpha);
  row.phi_at_phi_err_deg = where(peaks.phi);
  row.phi_at_angle_err_deg = where(peaks.angle);
  row.lit_min = peaks.lit_min;
  row.lit_max = peaks.lit_max;
  return row;
}

}  // namespace

void ValidateReadingsGrid(const ReadingsGrid& grid) {
  CheckGridValue("alpha_min_deg", grid.alpha_min_deg,
                 grid.alpha_min_deg >= 0.0 && grid.alpha_min_deg < 90.0,
                 "a finite angle in degrees with 0 <= alpha_min < 90");
  CheckGridSteps(grid.alpha_step_deg, grid.phi_step_deg);
}

std::vector<ErrorMapRow> ComputeSweptErrorMap(const sensor::PyramidSensor& sensor,
                                              const estimation::SunEstimator& estimator,
                                              const ReadingsGrid& grid, ErrorMeasure measure,
                                              int threads) {
  ValidateReadingsGrid(grid);
  CheckThreads(threads);
  const long n_phi = CountBelow(360.0, grid.phi_step_deg);
  const Sweep sweep{sensor, estimator, grid, measure,
                    CountBelow(90.0 - grid.alpha_min_deg, grid.alpha_step_deg)};
  const long n_blocks = std::min(n_phi, kBlocks);
  std::vector<std::vector<RowPeaks>> blocks(
      static_cast<std::size_t>(n_blocks),
      std::vector<RowPeaks>(static_cast<std::size_t>(sweep.n_alpha)));
  // Block b holds the azimuths [b·n_phi / n_blocks, (b + 1)·n_phi / n_blocks), whatever the
  // number of threads; each block is written only by the worker that took it.
  ParallelFor(n_blocks, threads, [&](long b) {
    for (long j = b * n_phi / n_blocks; j < (b + 1) * n_phi / n_blocks; ++j) {
      SweepAzimuth(sweep, j, &blocks[static_cast<std::size_t>(b)]);
    }
  });
  std::vector<ErrorMapRow> rows;
  rows.reserve(static_cast<std::size_t>(sweep.n_alpha));
  for (long k = 0; k < sweep.n_alpha; ++k) {
    RowPeaks merged;
    for (const auto& block : blocks) merged.Merge(block[static_cast<std::size_t>(k)]);
    rows.push_back(
        ToRow(merged, GridPoint(grid.alpha_min_deg, k, grid.alpha_step_deg), grid.phi_step_deg));
  }
  return rows;
}

ReadingResult SummarizeReading(std::string name, std::vector<ErrorMapRow> rows,
                               double alpha_m_deg) {
  ReadingResult result;
  result.name = std::move(name);
  const ErrorMapSummary summary = SummarizeErrorMap(rows);
  result.exact_up_to_deg = summary.largest_exact_alpha_deg;
  result.band = PeaksInBand(rows, alpha_m_deg);
  result.map_alpha_err = summary.alpha_err;
  result.map_phi_err = summary.phi_err;
  for (const ErrorMapRow& row : rows) {
    if (!AbovePaperBand(row.alpha_deg, alpha_m_deg)) continue;
    ++result.rows_above_band;
    result.above_alpha_err_rad = std::max(result.above_alpha_err_rad, row.max_alpha_err);
    result.above_phi_err_rad = std::max(result.above_phi_err_rad, row.max_phi_err);
  }
  result.peaks_in_band = summary.alpha_err.value > 0.0 && summary.phi_err.value > 0.0 &&
                         InPaperBand(summary.alpha_err.alpha_deg, alpha_m_deg) &&
                         InPaperBand(summary.phi_err.alpha_deg, alpha_m_deg);
  result.rows = std::move(rows);
  return result;
}

std::vector<ReadingResult> ExploreReadings(const sensor::PyramidSensor& sensor,
                                           const ReadingsGrid& grid, int threads) {
  using estimation::TwoFaceRoot;
  struct Spec {
    const char* name;
    estimation::PaperRule rule;
    ErrorMeasure measure;
  };
  const Spec specs[] = {
      {"as specified", {TwoFaceRoot::kNearBoresight, false}, ErrorMeasure::kLargestModulus},
      {"other root", {TwoFaceRoot::kFarFromBoresight, false}, ErrorMeasure::kLargestModulus},
      {"continuity", {TwoFaceRoot::kNearestPrevious, false}, ErrorMeasure::kLargestModulus},
      {"inverting K, near root",
       {TwoFaceRoot::kNearBoresight, true},
       ErrorMeasure::kLargestModulus},
      {"inverting K, other root",
       {TwoFaceRoot::kFarFromBoresight, true},
       ErrorMeasure::kLargestModulus},
      {"inverting K, continuity",
       {TwoFaceRoot::kNearestPrevious, true},
       ErrorMeasure::kLargestModulus},
      {"root agreeing with the dark faces",
       {TwoFaceRoot::kConsistentWithDarkFaces, false},
       ErrorMeasure::kLargestModulus},
      {"inverting K, root agreeing with the dark faces",
       {TwoFaceRoot::kConsistentWithDarkFaces, true},
       ErrorMeasure::kLargestModulus},
      {"modulus of the largest signed difference",
       {TwoFaceRoot::kNearBoresight, false},
       ErrorMeasure::kModulusOfLargestSigned},
  };
  ValidateReadingsGrid(grid);
  const double alpha_m_deg = RadToDeg(sensor.params().alpha_m);
  std::vector<ReadingResult> results;
  for (const Spec& spec : specs) {
    const estimation::PaperEstimator estimator(sensor, spec.rule);
    results.push_back(SummarizeReading(
        spec.name, ComputeSweptErrorMap(sensor, estimator, grid, spec.measure, threads),
        alpha_m_deg));
  }
  // The specified rule's map, ending at α_M + 4°.
  std::vector<ErrorMapRow> cut;
  for (const ErrorMapRow& row : results.front().rows) {
    if (!AbovePaperBand(row.alpha_deg, alpha_m_deg)) cut.push_back(row);
  }
  results.push_back(SummarizeReading("map cut at alpha_M + 4 deg", std::move(cut), alpha_m_deg));
  return results;
}

}  // namespace heliotrope::study

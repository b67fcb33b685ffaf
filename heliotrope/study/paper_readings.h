#pragma once
/// The readings of the paper's text that could give its Figs. 6-7 ("peak errors in the narrow
/// band α_M … α_M + 4°", lower above it), each measured as an error map of the paper's
/// estimator under that reading (docs/studies.md, "Readings of the paper").
///
/// A reading is a PaperRule (which two-face root, whether K is inverted), an error measure
/// (the largest |difference| over φ, or the modulus of the largest signed difference) and
/// the map's extent. The maps sweep α outward at each azimuth, one EstimatorState per azimuth,
/// so the rule that picks the root by continuity sees the Sun move as it would in a turn.

#include <optional>
#include <string>
#include <vector>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/study/error_map.h"
#include "heliotrope/study/paper_figures.h"

namespace heliotrope::study {

/// α = alpha_min_deg + k·alpha_step_deg < 90, φ = j·phi_step_deg < 360, in degrees.
struct ReadingsGrid {
  double alpha_min_deg = 0.0;   ///< [deg] first α, 0 ≤ α_min < 90
  double alpha_step_deg = 0.1;  ///< [deg] ≥ kMinStepDeg; the sweep takes one step per reading
  double phi_step_deg = 0.1;    ///< [deg] kMinStepDeg ≤ step ≤ 360
};

/// Throws ParameterError naming the field (alpha_min_deg, alpha_step_deg, phi_step_deg)
/// unless the grid is as documented above.
void ValidateReadingsGrid(const ReadingsGrid& grid);

enum class ErrorMeasure {
  kLargestModulus,          ///< max over φ of |α_true − α_rec| (and of the wrapped φ error)
  kModulusOfLargestSigned,  ///< |max over φ of (α_true − α_rec)| (φ: signed, wrapped to ±180°)
};

/// The error map of `estimator` with α swept outward at each azimuth: for each azimuth a
/// fresh EstimatorState, then one Update per α, ascending, with w_S = 0 and dt_s =
/// alpha_step_deg (a sweep at 1°/s; the stateless estimators ignore both). The currents are
/// the ideal sensor's, as in ComputeErrorMap. Rows as ComputeErrorMap's (with `measure` for
/// max_alpha_err and max_phi_err; the angle error is always the largest), one per α. The
/// azimuths are shared by `threads` ≥ 1 workers in fixed blocks whose row maxima are merged
/// in order, so the result does not depend on `threads`. Throws ParameterError on a bad grid
/// or thread count.
std::vector<ErrorMapRow> ComputeSweptErrorMap(const sensor::PyramidSensor& sensor,
                                              const estimation::SunEstimator& estimator,
                                              const ReadingsGrid& grid, ErrorMeasure measure,
                                              int threads);

/// One reading's map, summarised against the paper's claims.
struct ReadingResult {
  std::string name;
  /// [deg] the largest α up to which every row (from the grid's first) is exact (≤ 1e-6°).
  std::optional<double> exact_up_to_deg;
  BandPeaks band;                    ///< the largest errors in [α_M, α_M + 4°]
  double above_alpha_err_rad = 0.0;  ///< [rad] the largest α error above the band (0: none)
  double above_phi_err_rad = 0.0;    ///< [rad] the largest φ error above the band (0: none)
  long rows_above_band = 0;          ///< how many rows lie above α_M + 4° (0: the map is cut)
  ErrorPeak map_alpha_err;           ///< the whole map's largest α error and where
  ErrorPeak map_phi_err;             ///< the whole map's largest φ error and where
  bool peaks_in_band = false;        ///< both whole-map peaks lie in [α_M, α_M + 4°]
  std::vector<ErrorMapRow> rows;     ///< the map itself
};

/// The summary of one map's rows (α_M = the sensor's, in degrees).
ReadingResult SummarizeReading(std::string name, std::vector<ErrorMapRow> rows, double alpha_m_deg);

/// The readings, in this order: "as specified" (near-boresight root, K ignored), "other root"
/// (far root), "continuity" (nearest-previous root), "inverting K, near root", "inverting K,
/// other root", "inverting K, continuity", "root agreeing with the dark faces", "inverting K,
/// root agreeing with the dark faces", "modulus of the largest signed difference" (the
/// specified rule), "map cut at alpha_M + 4 deg" (the specified rule's rows up to α_M + 4°).
std::vector<ReadingResult> ExploreReadings(const sensor::PyramidSensor& sensor,
                                           const ReadingsGrid& grid, int threads);

}  // namespace heliotrope::study

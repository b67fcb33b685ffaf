#pragma once
/// Error maps of a sun-direction estimator (the paper's Figs. 6 and 7): for each α on a
/// grid, the largest recovery errors over the azimuths φ ∈ [0°, 360°).
///
/// The ideal sensor model gives the currents; the estimator recovers the direction; the
/// errors are |α_rec − α_true|, |φ_rec − φ_true| wrapped to ±180°, and the angle between
/// the two directions. A grid point where no face is lit (possible for small ε_PR) has no
/// estimate: it counts as lit = 0 and adds no error.

#include <optional>
#include <vector>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/study/grid.h"

namespace heliotrope::study {

/// The grid, in degrees because it is what the user types and what the CSV shows:
/// α = alpha_min_deg + k·alpha_step_deg < alpha_max_deg, φ = j·phi_step_deg < 360.
struct ErrorMapGrid {
  double alpha_min_deg = 60.0;  ///< [deg] first α, 0 ≤ α_min < α_max
  double alpha_max_deg = 90.0;  ///< [deg] α stays below this, ≤ 90
  double alpha_step_deg = 0.1;  ///< [deg] ≥ kMinStepDeg
  double phi_step_deg = 0.1;    ///< [deg] kMinStepDeg ≤ step ≤ 360
};

/// Throws ParameterError naming the field unless the grid is as documented above.
void ValidateErrorMapGrid(const ErrorMapGrid& grid);

struct ErrorMapRow {
  double alpha_deg;      ///< [deg] true off-boresight angle of the row
  double max_alpha_err;  ///< [rad] largest |α_rec − α_true| over φ
  double max_phi_err;    ///< [rad] largest |φ_rec − φ_true|, wrapped, over φ (0 at α = 0)
  double max_angle_err;  ///< [rad] largest angle between recovered and true direction
  double phi_at_alpha_err_deg;  ///< [deg] the φ where max_alpha_err occurs
  double phi_at_phi_err_deg;    ///< [deg] the φ where max_phi_err occurs
  double phi_at_angle_err_deg;  ///< [deg] the φ where max_angle_err occurs
  int lit_min;                  ///< fewest lit faces over φ
  int lit_max;                  ///< most lit faces over φ
};

/// One row per α of the grid, in order. `threads` ≥ 1 workers share the rows; the result
/// does not depend on their number. Throws ParameterError on a bad grid or thread count.
std::vector<ErrorMapRow> ComputeErrorMap(const sensor::PyramidSensor& sensor,
                                         const estimation::SunEstimator& estimator,
                                         const ErrorMapGrid& grid, int threads);

/// "Exact" recovery: an angle error within 1e-6°, as atan2(|a×b|, a·b) measures it.
inline constexpr double kExactToleranceRad = DegToRad(1e-6);

struct ErrorPeak {
  double value = 0.0;      ///< [rad] the largest error on the map
  double alpha_deg = 0.0;  ///< [deg] where: true α
  double phi_deg = 0.0;    ///< [deg] where: true φ
};

struct ErrorMapSummary {
  /// [deg] the largest α up to which every row (from the first) is exact; none if the first
  /// row already is not.
  std::optional<double> largest_exact_alpha_deg;
  ErrorPeak alpha_err;
  ErrorPeak phi_err;
  ErrorPeak angle_err;
};

ErrorMapSummary SummarizeErrorMap(const std::vector<ErrorMapRow>& rows);

}  // namespace heliotrope::study

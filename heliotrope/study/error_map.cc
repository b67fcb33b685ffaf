#include "heliotrope/study/error_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "heliotrope/core/parallel.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/grid.h"

namespace heliotrope::study {
namespace {

// The angle whose chord on the unit circle is sqrt(chord2): 2·asin(chord / 2). Monotone,
// so the largest chord over a row gives its largest angle with one asin per row.
double AngleFromChord2(double chord2) {
  return 2.0 * std::asin(std::min(1.0, 0.5 * std::sqrt(chord2)));
}

struct Table {
  std::vector<double> cos_phi;
  std::vector<double> sin_phi;
};

ErrorMapRow ComputeRow(const sensor::PyramidSensor& sensor,
                       const estimation::SunEstimator& estimator, const Table& table,
                       double phi_step_deg, double alpha_deg) {
  const double alpha = DegToRad(alpha_deg);
  const double cos_alpha = std::cos(alpha);
  const double sin_alpha = std::sin(alpha);
  const bool azimuth_defined = sin_alpha > 0.0;
  const double k = sensor.IlluminationFromCosAlpha(cos_alpha);  // the same for the whole row

  // Per row, the extremes of monotone quantities (which point, and what it was); the
  // angles follow at the end. α_rec falls as X_rec grows on the unit sphere.
  double max_chord3 = -1.0, max_phi_key = -1.0;
  std::size_t at_chord3 = 0, at_phi = 0, at_x_min = 0, at_x_max = 0;
  Eigen::Vector3d x_min_sun(2.0, 0.0, 0.0), x_max_sun(-2.0, 0.0, 0.0),
      phi_sun = Eigen::Vector3d::Zero();
  int lit_min = 4, lit_max = 0;

  const std::size_t n_phi = table.cos_phi.size();
  for (std::size_t j = 0; j < n_phi; ++j) {
    const double c = table.cos_phi[j];
    const double s = table.sin_phi[j];
    const Eigen::Vector3d sun(cos_alpha, sin_alpha * c, sin_alpha * s);
    const sensor::Currents currents = sensor::MeasureCurrentsWithIllumination(sensor, sun, k);
    const estimation::SunEstimate estimate = estimator.Estimate(currents);
    const int lit = estimate.ok() ? estimate.lit : 0;
    lit_min = std::min(lit_min, lit);
    lit_max = std::max(lit_max, lit);
    if (!estimate.ok()) continue;
    const Eigen::Vector3d& rec = estimate.sun_S;

    const double chord3 = (rec - sun).squaredNorm();
    if (chord3 > max_chord3) max_chord3 = chord3, at_chord3 = j;
    if (rec.x() < x_min_sun.x()) x_min_sun = rec, at_x_min = j;
    if (rec.x() > x_max_sun.x()) x_max_sun = rec, at_x_max = j;
    if (azimuth_defined) {
      // A key monotone in the azimuth error Δ ∈ [0, π] that needs no square root: sin²Δ
      // while the recovered azimuth is within 90° (cos Δ > 0), 2 − sin²Δ beyond; sin²Δ
      // = cross² / ρ², with ρ² = Y² + Z² of the recovered vector. A recovered vector on
      // the boresight (ρ = 0) has φ_rec = 0 by the atan2 convention.
      const double rho2 = rec.y() * rec.y() + rec.z() * rec.z();
      double key;
      if (rho2 > 0.0) {
        const double cross = c * rec.z() - s * rec.y();
        const double sin2 = cross * cross / rho2;
        key = c * rec.y() + s * rec.z() > 0.0 ? sin2 : 2.0 - sin2;
      } else {  // (Y, Z) = (1, 0) for φ_rec = 0: cross = −s, dot = c
        key = c > 0.0 ? s * s : 2.0 - s * s;
      }
      if (key > max_phi_key) max_phi_key = key, at_phi = j, phi_sun = rec;
    }
  }

  ErrorMapRow row{};
  row.alpha_deg = alpha_deg;
  row.lit_min = lit_min;
  row.lit_max = lit_max;
  const auto phi_deg = [&](std::size_t j) {
    return GridPoint(0.0, static_cast<long>(j), phi_step_deg);
  };
  if (max_chord3 >= 0.0) {
    row.max_angle_err = AngleFromChord2(max_chord3);
    row.phi_at_angle_err_deg = phi_deg(at_chord3);
    const double over = alpha - OffBoresightAngle(x_max_sun);   // α_rec below α_true
    const double under = OffBoresightAngle(x_min_sun) - alpha;  // α_rec above α_true
    row.max_alpha_err = std::max({0.0, over, under});
    row.phi_at_alpha_err_deg = phi_deg(over >= under ? at_x_max : at_x_min);
  }
  if (max_phi_key >= 0.0) {
    // The azimuth error at the worst point, exactly: atan2(|cross|, dot) in the YZ plane.
    const double c = table.cos_phi[at_phi];
    const double s = table.sin_phi[at_phi];
    const bool on_axis = phi_sun.y() == 0.0 && phi_sun.z() == 0.0;
    const double y = on_axis ? 1.0 : phi_sun.y();
    const double z = on_axis ? 0.0 : phi_sun.z();
    row.max_phi_err = std::atan2(std::abs(c * z - s * y), c * y + s * z);
    row.phi_at_phi_err_deg = phi_deg(at_phi);
  }
  return row;
}

}  // namespace

void ValidateErrorMapGrid(const ErrorMapGrid& grid) {
  CheckGridValue("alpha_max_deg", grid.alpha_max_deg,
                 grid.alpha_max_deg > 0.0 && grid.alpha_max_deg <= 90.0,
                 "a finite angle in degrees with 0 < alpha_max <= 90");
  CheckGridValue("alpha_min_deg", grid.alpha_min_deg,
                 grid.alpha_min_deg >= 0.0 && grid.alpha_min_deg < grid.alpha_max_deg,
                 "a finite angle in degrees with 0 <= alpha_min < alpha_max");
  CheckGridSteps(grid.alpha_step_deg, grid.phi_step_deg);
}

std::vector<ErrorMapRow> ComputeErrorMap(const sensor::PyramidSensor& sensor,
                                         const estimation::SunEstimator& estimator,
                                         const ErrorMapGrid& grid, int threads) {
  ValidateErrorMapGrid(grid);
  CheckThreads(threads);
  Table table;
  const long n_phi = CountBelow(360.0, grid.phi_step_deg);
  table.cos_phi.resize(static_cast<std::size_t>(n_phi));
  table.sin_phi.resize(static_cast<std::size_t>(n_phi));
  for (long j = 0; j < n_phi; ++j) {
    const double phi = DegToRad(GridPoint(0.0, j, grid.phi_step_deg));
    table.cos_phi[static_cast<std::size_t>(j)] = std::cos(phi);
    table.sin_phi[static_cast<std::size_t>(j)] = std::sin(phi);
  }
  const long n_alpha = CountBelow(grid.alpha_max_deg - grid.alpha_min_deg, grid.alpha_step_deg);
  std::vector<ErrorMapRow> rows(static_cast<std::size_t>(n_alpha));

  // Rows are handed out one at a time, so a slow band (many two-face points) cannot leave
  // a worker idle; each row is written only by the worker that took it.
  ParallelFor(n_alpha, threads, [&](long k) {
    const double alpha_deg = GridPoint(grid.alpha_min_deg, k, grid.alpha_step_deg);
    rows[static_cast<std::size_t>(k)] =
        ComputeRow(sensor, estimator, table, grid.phi_step_deg, alpha_deg);
  });
  return rows;
}

ErrorMapSummary SummarizeErrorMap(const std::vector<ErrorMapRow>& rows) {
  ErrorMapSummary summary;
  bool exact_so_far = true;
  const auto update = [](ErrorPeak& peak, double value, double alpha_deg, double phi_deg) {
    if (value > peak.value) peak = {value, alpha_deg, phi_deg};
  };
  for (const ErrorMapRow& row : rows) {
    exact_so_far = exact_so_far && row.max_angle_err <= kExactToleranceRad;
    if (exact_so_far) summary.largest_exact_alpha_deg = row.alpha_deg;
    update(summary.alpha_err, row.max_alpha_err, row.alpha_deg, row.phi_at_alpha_err_deg);
    update(summary.phi_err, row.max_phi_err, row.alpha_deg, row.phi_at_phi_err_deg);
    update(summary.angle_err, row.max_angle_err, row.alpha_deg, row.phi_at_angle_err_deg);
  }
  return summary;
}

}  // namespace heliotrope::study

#include "heliotrope/estimation/sun_estimate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "heliotrope/core/parameter_error.h"

namespace heliotrope::estimation {

void ValidateConsistencyTolerance(double tolerance) {
  if (!std::isfinite(tolerance) || !(tolerance > 0.0)) {
    throw ParameterError("consistency_tolerance", fmt::format("{}", tolerance),
                         "a finite fraction of I_max > 0");
  }
}

void ValidateExcludedFace(int face) {
  if (face != -1 && !NamesFace(face)) {
    throw ParameterError("excluded_face", fmt::format("{}", face),
                         "-1 (no face excluded) or a face 0, 1, 2 or 3");
  }
}

std::string_view StatusName(EstimateStatus status) {
  switch (status) {
    case EstimateStatus::kOk:
      return "ok";
    case EstimateStatus::kNoSun:
      return "no_sun";
    case EstimateStatus::kNotFinite:
      return "not_finite";
    case EstimateStatus::kNegative:
      return "negative";
    case EstimateStatus::kOverRange:
      return "over_range";
    case EstimateStatus::kInconsistent:
      return "inconsistent";
    case EstimateStatus::kCoasting:
      return "coasting";
  }
  return "unknown";
}

EstimateStatus CheckCurrents(const sensor::Currents& currents, double i_max, int* bad_face) {
  const double limit = i_max * (1.0 + kOverRangeTolerance);
  bool any_lit = false;
  for (int n = 0; n < 4; ++n) {
    const double i = currents[n];
    EstimateStatus status = EstimateStatus::kOk;
    if (!std::isfinite(i)) {
      status = EstimateStatus::kNotFinite;
    } else if (i < 0.0) {
      status = EstimateStatus::kNegative;
    } else if (i > limit) {
      status = EstimateStatus::kOverRange;
    }
    if (status != EstimateStatus::kOk) {
      *bad_face = n;
      return status;
    }
    any_lit = any_lit || i > 0.0;
  }
  *bad_face = -1;
  return any_lit ? EstimateStatus::kOk : EstimateStatus::kNoSun;
}

EstimateStatus CheckCurrentsExcluding(const sensor::Currents& currents, double i_max,
                                      int excluded_face, int* bad_face) {
  sensor::Currents used = currents;
  used[static_cast<std::size_t>(excluded_face)] = 0.0;  // not read: a good, dark value
  return CheckCurrents(used, i_max, bad_face);
}

std::string DescribeStatus(const SunEstimate& estimate, const sensor::Currents& currents,
                           double i_max, double consistency_tolerance) {
  const int n = estimate.bad_face;
  const double i = (n >= 0 && n < 4) ? currents[n] : 0.0;
  switch (estimate.status) {
    case EstimateStatus::kOk:
      return {};
    case EstimateStatus::kNoSun:
      return "all four currents are zero: the Sun is outside the sensor's field of view";
    case EstimateStatus::kNotFinite:
      return fmt::format("current i{} = {} is not finite; currents must be finite numbers", n + 1,
                         i);
    case EstimateStatus::kNegative:
      return fmt::format("current i{} = {} is negative; currents must be >= 0", n + 1, i);
    case EstimateStatus::kOverRange:
      return fmt::format(
          "current i{} = {} exceeds I_max = {} by more than the relative tolerance {}; "
          "currents must be <= {}",
          n + 1, i, i_max, kOverRangeTolerance, i_max * (1.0 + kOverRangeTolerance));
    case EstimateStatus::kInconsistent:
      return fmt::format(
          "no Sun direction gives these currents: the sensor model's best fit misses them by "
          "{:.3g} I_max; readings must be within the consistency tolerance {:.3g} I_max of a fit",
          estimate.residual, consistency_tolerance);
    case EstimateStatus::kCoasting:
      return "no reading to use: the track, propagated with the gyro, says the Sun is well "
             "inside the field of view (an eclipse)";
  }
  return "unknown status";
}

FaceMisses ModelFaceMisses(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                           const Eigen::Vector3d& sun_S) {
  const double k = sensor.IlluminationFromCosAlpha(sun_S.x());
  const double c = sensor.cos_eps_pr();
  const double inv_i_max = 1.0 / sensor.params().i_max;
  FaceMisses m;
  for (std::size_t n = 0; n < 4; ++n) {
    const double u = sensor.normals()[n].dot(sun_S);  // cos ε_n
    const double g = currents[n] * inv_i_max;
    m.lit[n] = std::abs(k * u - g) + k * std::max(0.0, c - u);
    m.dark[n] = g + k * std::max(0.0, u - c);
  }
  return m;
}

double ModelResidual(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                     const Eigen::Vector3d& sun_S) {
  const FaceMisses m = ModelFaceMisses(sensor, currents, sun_S);
  double residual = 0.0;
  for (std::size_t n = 0; n < 4; ++n) residual = std::max(residual, std::min(m.lit[n], m.dark[n]));
  return residual;
}

FaceMisses ModelFaceMisses(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                           const Eigen::Vector3d& sun_S, int excluded_face) {
  FaceMisses m = ModelFaceMisses(sensor, currents, sun_S);
  if (NamesFace(excluded_face)) {
    m.lit[static_cast<std::size_t>(excluded_face)] = 0.0;
    m.dark[static_cast<std::size_t>(excluded_face)] = 0.0;
  }
  return m;
}

double ModelResidual(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                     const Eigen::Vector3d& sun_S, int excluded_face) {
  if (!NamesFace(excluded_face)) return ModelResidual(sensor, currents, sun_S);
  const FaceMisses m = ModelFaceMisses(sensor, currents, sun_S, excluded_face);
  double residual = 0.0;
  for (std::size_t n = 0; n < 4; ++n) residual = std::max(residual, std::min(m.lit[n], m.dark[n]));
  return residual;
}

bool ReadCurrentsExcluding(const sensor::Currents& currents, double i_max, int excluded_face,
                           SunEstimate* estimate, LitReadings* readings) {
  if (!NamesFace(excluded_face)) return ReadCurrents(currents, i_max, estimate, readings);
  sensor::Currents used = currents;
  used[static_cast<std::size_t>(excluded_face)] = 0.0;  // unknown: neither lit nor read
  return ReadCurrents(used, i_max, estimate, readings);
}

bool ReadCurrents(const sensor::Currents& currents, double i_max, SunEstimate* estimate,
                  LitReadings* readings) {
  estimate->status = CheckCurrents(currents, i_max, &estimate->bad_face);
  if (!estimate->ok()) return false;
  const double inv_i_max = 1.0 / i_max;
  readings->count = 0;
  for (int n = 0; n < 4; ++n) {
    const double g = std::min(currents[n] * inv_i_max, 1.0);  // within tolerance of I_max → I_max
    readings->g[static_cast<std::size_t>(n)] = g;
    if (g > 0.0) readings->faces[static_cast<std::size_t>(readings->count++)] = n;
  }
  estimate->lit = readings->count;
  return true;
}

Eigen::Vector3d FourFaceLeastSquares(const sensor::PyramidSensor& sensor,
                                     const std::array<double, 4>& g) {
  return {(g[0] + g[1] + g[2] + g[3]) / (4.0 * sensor.cos_beta()),
          (g[2] - g[3]) / (2.0 * sensor.sin_beta()), (g[0] - g[1]) / (2.0 * sensor.sin_beta())};
}

Eigen::Vector3d LitFacesSolution(const sensor::PyramidSensor& sensor, const LitReadings& readings) {
  if (readings.count == 4) return FourFaceLeastSquares(sensor, readings.g);
  Eigen::Matrix3d rows;
  Eigen::Vector3d rhs;
  for (int r = 0; r < 3; ++r) {
    const auto n = static_cast<std::size_t>(readings.faces[static_cast<std::size_t>(r)]);
    rows.row(r) = sensor.normals()[n].transpose();
    rhs[r] = readings.g[n];
  }
  return rows.partialPivLu().solve(rhs);
}

Eigen::Vector3d UnitOrBoresight(const Eigen::Vector3d& v) {
  return TryNormalize(v).value_or(Eigen::Vector3d::UnitX());
}

}  // namespace heliotrope::estimation

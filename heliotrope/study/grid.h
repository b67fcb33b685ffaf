#pragma once
/// Grid points of the studies, in degrees as the user types them.

#include <cmath>

namespace heliotrope::study {

/// The finest step a study grid takes. [deg]
inline constexpr double kMinStepDeg = 1e-4;

/// How many grid points k·step lie below `span` (at least 1); the 1e-9 keeps 30 / 0.01 from
/// becoming 3000.0000000000005 and so 3001.
inline long CountBelow(double span, double step) {
  const double n = std::ceil(span / step - 1e-9);
  return n < 1.0 ? 1L : static_cast<long>(n);
}

/// [deg] What GridPoint rounds to: two grid points within it are the same point.
inline constexpr double kGridRoundingDeg = 1e-9;

/// The check every study grid makes of each of its values: throws ParameterError(field, the
/// value, allowed) unless `value` is finite and `ok`.
void CheckGridValue(const char* field, double value, bool ok, const char* allowed);

/// The steps of an (alpha, phi) grid (the error map's and the swept readings'): throws
/// ParameterError("alpha_step_deg" or "phi_step_deg", the value, allowed) unless both are
/// finite, alpha_step_deg >= kMinStepDeg and kMinStepDeg <= phi_step_deg <= 360.
void CheckGridSteps(double alpha_step_deg, double phi_step_deg);

/// Throws ParameterError("threads", …, "an integer >= 1") unless `threads` ≥ 1.
void CheckThreads(int threads);

/// start + k·step, rounded to 1e-9 so that 60 + 3·0.1 is written 60.3, not
/// 60.300000000000004; far below any step a study uses, and the rounded value is the one
/// the study evaluates, so what the CSV shows is exactly what was computed.
inline double GridPoint(double start, long k, double step) {
  return std::round((start + static_cast<double>(k) * step) * 1e9) / 1e9;
}

}  // namespace heliotrope::study

#include "heliotrope/estimation/cell_isolation.h"

#include <limits>

namespace heliotrope::estimation {
namespace {

// Whether an estimate says a direction fits the readings it used, and the fit's miss.
bool Consistent(const SunEstimate& e, double* residual) {
  switch (e.status) {
    case EstimateStatus::kOk:
      *residual = e.residual;
      return true;
    case EstimateStatus::kNoSun:  // no face lit: the Sun out of view (or behind the excluded one)
      *residual = 0.0;
      return true;
    case EstimateStatus::kInconsistent:
      *residual = e.residual;
      return false;
    default:  // not a reading at all; kCoasting is the tracking estimator's, not the model's
      *residual = std::numeric_limits<double>::infinity();
      return false;
  }
}

}  // namespace

std::string_view IsolationStatusName(IsolationStatus status) {
  switch (status) {
    case IsolationStatus::kNoneNeeded:
      return "none_needed";
    case IsolationStatus::kIsolated:
      return "isolated";
    case IsolationStatus::kAmbiguous:
      return "ambiguous";
    case IsolationStatus::kUnexplained:
      return "unexplained";
  }
  return "unknown";
}

CellIsolator::CellIsolator(const sensor::PyramidSensor& sensor, double tolerance)
    : model_(sensor, tolerance) {}

CellIsolation CellIsolator::Isolate(const sensor::Currents& currents) const {
  CellIsolation result;
  if (Consistent(model_.Estimate(currents), &result.residual)) return result;
  for (int n = 0; n < 4; ++n) {
    const auto face = static_cast<std::size_t>(n);
    result.suspect[face] = Consistent(model_.Estimate(currents, n), &result.residual_without[face]);
    if (result.suspect[face]) {
      ++result.n_suspects;
      result.face = n;
      if (result.likeliest < 0 ||
          result.residual_without[face] <
              result.residual_without[static_cast<std::size_t>(result.likeliest)])
        result.likeliest = n;
    }
  }
  if (result.n_suspects == 1) {
    result.status = IsolationStatus::kIsolated;
  } else {
    result.status =
        result.n_suspects == 0 ? IsolationStatus::kUnexplained : IsolationStatus::kAmbiguous;
    result.face = -1;
  }
  return result;
}

CellIsolation IsolateCell(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                          double tolerance) {
  return CellIsolator(sensor, tolerance).Isolate(currents);
}

}  // namespace heliotrope::estimation

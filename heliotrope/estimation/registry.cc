#include "heliotrope/estimation/registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/model_estimator.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/estimation/tracking_estimator.h"
#include "heliotrope/estimation/wls_estimator.h"

namespace heliotrope::estimation {
namespace {
constexpr std::array<std::string_view, 4> kNames = {"paper", "model", "wls", "tracking"};
}  // namespace

std::span<const std::string_view> EstimatorNames() { return kNames; }

void ValidateEstimatorName(std::string_view name) {
  if (std::find(kNames.begin(), kNames.end(), name) == kNames.end()) {
    throw ParameterError("estimator", fmt::format("\"{}\"", name),
                         fmt::format("one of: {}", fmt::join(kNames, ", ")));
  }
}

std::unique_ptr<SunEstimator> MakeEstimator(std::string_view name,
                                            const sensor::PyramidSensor& sensor,
                                            double consistency_tolerance, double coast_max_s) {
  ValidateEstimatorName(name);
  ValidateConsistencyTolerance(consistency_tolerance);
  if (name == "model") return std::make_unique<ModelEstimator>(sensor, consistency_tolerance);
  if (name == "tracking") {
    return std::make_unique<TrackingEstimator>(sensor, consistency_tolerance, 0.08726646259971647,
                                               1e-9, coast_max_s);
  }
  if (name == "wls") return std::make_unique<WlsEstimator>(sensor);
  return std::make_unique<PaperEstimator>(sensor);
}

}  // namespace heliotrope::estimation

#pragma once
/// The estimators selectable by name (`--estimator NAME`, config key estimator.name).

#include <memory>
#include <span>
#include <string_view>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/estimation/tracking_estimator.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

/// The names MakeEstimator accepts, in the order the docs list them.
std::span<const std::string_view> EstimatorNames();

/// The estimator called `name` for `sensor`, every one behind SunEstimator: a run calls
/// Update each cycle with its EstimatorState. "tracking" (TrackingEstimator) is stateful; for a
/// single reading (Estimate) it is the model-inverting snapshot. The estimators
/// that fit the model (model, tracking) call a reading inconsistent when their best fit misses
/// it by more than `consistency_tolerance` [× I_max]. Throws ParameterError ("estimator")
/// naming the allowed names when there is none of that name, or ("consistency_tolerance")
/// for a tolerance that is not finite and > 0. `coast_max_s` [s]: the tracking estimator's
/// longest coast through an eclipse (TrackingEstimator).
std::unique_ptr<SunEstimator> MakeEstimator(
    std::string_view name, const sensor::PyramidSensor& sensor,
    double consistency_tolerance = kDefaultConsistencyTolerance,
    double coast_max_s = kDefaultCoastMaxS);

/// Throws like MakeEstimator when `name` is not an estimator's name.
void ValidateEstimatorName(std::string_view name);

}  // namespace heliotrope::estimation

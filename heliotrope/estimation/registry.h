#pragma once
/// The estimators selectable by name (`--estimator NAME`, config key estimator.name).

#include <memory>
#include <span>
#include <string_view>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

/// The names MakeEstimator accepts, in the order the docs list them.
std::span<const std::string_view> EstimatorNames();

/// The estimator called `name` for `sensor`. "tracking" is stateful (TrackingEstimator, used
/// by the simulation); for a single reading it is the model-inverting snapshot. Throws
/// ParameterError ("estimator") naming the allowed names when there is none of that name.
std::unique_ptr<SunEstimator> MakeEstimator(std::string_view name,
                                            const sensor::PyramidSensor& sensor);

/// Throws like MakeEstimator when `name` is not an estimator's name.
void ValidateEstimatorName(std::string_view name);

}  // namespace heliotrope::estimation

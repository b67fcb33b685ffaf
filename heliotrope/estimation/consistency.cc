#include "heliotrope/estimation/consistency.h"

#include <cmath>

#include "heliotrope/math/angles.h"

namespace heliotrope::estimation {

bool ReproducesReadings(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                        const Eigen::Vector3d& sun_S, double tolerance) {
  const sensor::Currents predicted = sensor::MeasureCurrents(sensor, sun_S);
  const double limit = tolerance * sensor.params().i_max;
  bool consistent = true;
  for (int n = 0; n < 4; ++n)
    consistent = consistent && std::abs(predicted[n] - currents[n]) <= limit;
  return consistent;
}

GuardedEstimate GuardEstimate(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                              const SunEstimate& estimate, double tolerance) {
  if (ReproducesReadings(sensor, currents, estimate.sun_S, tolerance))
    return {estimate.sun_S, true};
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (int n = 0; n < 4; ++n) weighted += currents[n] * sensor.normals()[n];
  return {TryNormalize(weighted).value_or(estimate.sun_S), false};
}

bool ReproducesReadings(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                        const Eigen::Vector3d& sun_S, double tolerance, int excluded_face) {
  if (!NamesFace(excluded_face)) return ReproducesReadings(sensor, currents, sun_S, tolerance);
  const sensor::Currents predicted = sensor::MeasureCurrents(sensor, sun_S);
  const double limit = tolerance * sensor.params().i_max;
  bool consistent = true;
  for (int n = 0; n < 4; ++n) {
    if (n != excluded_face) consistent = consistent && std::abs(predicted[n] - currents[n]) <= limit;
  }
  return consistent;
}

GuardedEstimate GuardEstimate(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                              const SunEstimate& estimate, double tolerance, int excluded_face) {
  if (!NamesFace(excluded_face)) return GuardEstimate(sensor, currents, estimate, tolerance);
  if (ReproducesReadings(sensor, currents, estimate.sun_S, tolerance, excluded_face))
    return {estimate.sun_S, true};
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (int n = 0; n < 4; ++n) {
    if (n != excluded_face) weighted += currents[n] * sensor.normals()[n];
  }
  return {TryNormalize(weighted).value_or(estimate.sun_S), false};
}

}  // namespace heliotrope::estimation

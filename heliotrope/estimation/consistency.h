#pragma once
/// The consistency check of an estimate: does the sensor model, fed with the estimated
/// direction, give back the readings? And the guard built on it, which picks the direction
/// the CSO guidance steers by (docs/control.md, "The guard"). It sits here, beside the
/// estimators, so that the controller sees only a direction and never the sensor model.

#include <Eigen/Core>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

/// True when the plain sensor model with the Sun at `sun_S` (unit, in S) reproduces every
/// current within `tolerance`·I_max. This is the plain model's miss, not ModelResidual: a face
/// that noise put on the other side of its cut-off counts here, where the estimators'
/// consistency check lets it fit. Pure, allocation-free.
bool ReproducesReadings(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                        const Eigen::Vector3d& sun_S, double tolerance);

/// ReproducesReadings on the three faces other than `excluded_face` (0…3), whose current is
/// unknown and not compared; a value that names no face compares all four.
bool ReproducesReadings(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                        const Eigen::Vector3d& sun_S, double tolerance, int excluded_face);

/// The sun vector to steer by, and whether it is the estimator's own.
struct GuardedEstimate {
  Eigen::Vector3d sun_S;  ///< [-] unit, in S
  bool consistent;        ///< the estimate reproduces all four readings
};

/// Our guard against the recovery's gross errors (the paper leaves its controller to its
/// ref. [6]): an estimate is used as it is when it ReproducesReadings — true wherever the
/// recovery is exact, and also for the two-fold mirror ambiguity just above α_gr, whose errors
/// shrink as the turn proceeds. Otherwise (the shaded band above α_M, where the two-face root
/// can land on the far side of the boresight) it gives Σ i_n n_n, the current-weighted mean
/// of the lit faces' normals, which always points into the lit faces' quadrant; the turn is
/// rate-limited, so only its direction matters until the estimate becomes consistent.
/// `estimate` must be ok. Pure, allocation-free.
GuardedEstimate GuardEstimate(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                              const SunEstimate& estimate, double tolerance);

/// GuardEstimate from three cells: the estimate is checked on the faces other than
/// `excluded_face` (ReproducesReadings with it), and the fallback weights only their normals.
/// A value that names no face is GuardEstimate.
GuardedEstimate GuardEstimate(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                              const SunEstimate& estimate, double tolerance, int excluded_face);

}  // namespace heliotrope::estimation

#pragma once
/// The Sun and the Moon seen from the Earth (docs/environment.md), by ERFA: eraEpv00 (the
/// Earth's barycentric and heliocentric position and velocity, VSOP2000-based, BCRS with ICRF
/// axes) for the Sun, eraMoon98 (Meeus' abridged ELP, GCRS) for the Moon. Geocentric
/// vectors [km, km/s] with ICRF axes; the light-time and aberration are neglected (20 arcsec
/// on the Sun's direction, docs/environment.md).
///
/// GeocentricBodies calls ERFA (tens of microseconds); EphemerisTable samples it sparsely over
/// a run and interpolates (cubic Hermite on positions and velocities), allocation-free per
/// call, so that the simulation can ask every control cycle.

#include <Eigen/Core>
#include <vector>

#include "heliotrope/environment/time_scales.h"

namespace heliotrope::environment {

struct BodyStates {
  Eigen::Vector3d sun_km = Eigen::Vector3d::Zero();     ///< [km] geocentric Sun
  Eigen::Vector3d sun_km_s = Eigen::Vector3d::Zero();   ///< [km/s] its velocity
  Eigen::Vector3d moon_km = Eigen::Vector3d::Zero();    ///< [km] geocentric Moon
  Eigen::Vector3d moon_km_s = Eigen::Vector3d::Zero();  ///< [km/s] its velocity
};

/// The Sun and the Moon from the geocentre at `t` (its TDB). Pure.
BodyStates GeocentricBodies(const Instant& t);

/// GeocentricBodies sampled every `step_s` over [0, duration_s] after `start`, interpolated
/// between samples. The interpolation error (docs/environment.md, measured by the tests) is
/// below 1 m on the Moon and the Sun at the default step of 6 hours.
class EphemerisTable {
 public:
  static constexpr double kDefaultStepS = 21600.0;  ///< [s] 6 h
  /// Throws ParameterError for a non-finite or negative duration or a step that is not > 0.
  EphemerisTable(const Instant& start, double duration_s, double step_s = kDefaultStepS);

  /// [s] after `start`; beyond [0, duration] the first or last interval's cubic extrapolates.
  BodyStates At(double t_s) const;

  const Instant& start() const { return start_; }

 private:
  Instant start_;
  double step_s_;
  std::vector<BodyStates> samples_;  // at k * step_s, k = 0..n (n >= 1)
};

}  // namespace heliotrope::environment

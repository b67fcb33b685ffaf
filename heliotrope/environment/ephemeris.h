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

/// The Sun and the Moon from the geocentre at `t` (eraEpv00 at its TDB, eraMoon98 at its TT).
/// Pure.
BodyStates GeocentricBodies(const Instant& t);

/// GeocentricBodies sampled every `step_s` over [0, duration_s] after `start`, interpolated
/// between samples. The interpolation error (docs/environment.md; measured by
/// ephemeris_test over ten days at quarter points of every interval) at the default step of
/// 2 hours: 0.24 m on the Moon, 0.014 m on the Sun (6 h: 20 m and 0.21 m; it grows as
/// step⁴). The table's Moon velocity is the derivative of eraMoon98's position (a central
/// difference), which differs from eraMoon98's own velocity by up to 5 mm/s.
class EphemerisTable {
 public:
  static constexpr double kDefaultStepS = 7200.0;  ///< [s] 2 h
  /// Throws ParameterError for a non-finite or negative duration, a step that is not > 0 or
  /// more than 1e6 intervals. Samples at k·step_s for k = 0..max(1, ⌈duration/step⌉).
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

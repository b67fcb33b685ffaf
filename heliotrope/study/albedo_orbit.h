#pragma once
/// The central body's reflected light over one orbit (docs/albedo.md, "Over an orbit"): on
/// each face in hold (the Sun on the boresight) and the largest any attitude gives, and the
/// Sun-direction error it makes each single-reading estimator commit in hold, without and
/// with the flight software's dark threshold.

#include <string>
#include <vector>

#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::study {

struct AlbedoOrbitPoint {
  double t_s;                   ///< [s] from the orbit's start
  double sun_zenith_rad;        ///< [rad] ψ, the Sun's angle from the zenith
  double sun_fraction;          ///< [-] visible fraction of the solar disc
  double lit_visible_fraction;  ///< [-] of the body's visible disc
  /// [I_max] in hold, roll 0 (the nadir at azimuth 0 in S, towards +Y)
  sensor::Currents hold{0.0, 0.0, 0.0, 0.0};
  double hold_max = 0.0;   ///< [I_max] the largest on any face at any roll in hold
  double worst = 0.0;      ///< [I_max] the largest on any face in any attitude (a search)
  /// [rad] in hold at roll 0, the angle from the estimate to the Sun, per estimator (the
  /// study's order); −1 where it gives none. Without and with the dark threshold.
  std::vector<double> error_rad, error_threshold_rad;
};

struct AlbedoOrbitStudy {
  double period_s = 0.0;
  double sin_angular_radius = 0.0;  ///< R / a
  double albedo = 0.0;              ///< ρ of the central body
  double threshold = 0.0;           ///< [I_max] the dark threshold of the second errors
  std::vector<std::string> estimators;
  std::vector<AlbedoOrbitPoint> points;
};

/// [s] The study's step unless told otherwise (`albedo-orbit --step-s`, and the report's).
inline constexpr double kAlbedoOrbitDefaultStepS = 30.0;

/// Over one period of `scenario`'s circular orbit, every `step_s`: the central body's light only (the Earth seen from the Moon gives
/// at most 6e-5 I_max), the Sun at 1 AU, with the sun's eclipse fraction on the direct
/// currents. The worst attitude is searched on grids of the body's direction (6°, then 1.5°
/// around the best) and of the Sun's azimuth about it, tabulated in ψ every 3°; it is never
/// below hold_max. `threshold` defaults to the scenario's albedo.fsw_dark_threshold (0: 0.08).
/// Throws ParameterError without an orbit, for an eccentric one (the worst attitude is
/// tabulated at one R/a) or for step_s outside (0, period]. The worst attitude's search runs
/// on `threads` workers (ParallelFor); the result does not depend on them.
AlbedoOrbitStudy StudyAlbedoOverOrbit(const sim::Scenario& scenario, double step_s,
                                      int threads = 1);

}  // namespace heliotrope::study

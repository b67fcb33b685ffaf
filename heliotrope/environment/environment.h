#pragma once
/// The world the spacecraft flies through (docs/environment.md): where the Sun is seen from
/// the spacecraft, how far it is, and how much of its disc the Moon or the Earth hides.
///
/// Frame N has the axes of the ICRF (the GCRS for geocentric vectors) and its origin at the
/// central body. With no central body ("none", the default and the paper's case) the Sun is
/// fixed in N at the scenario's sun_N, 1 AU away and never hidden, and no Environment is
/// built: the simulation then runs exactly as without this layer.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>

#include "heliotrope/math/angles.h"

namespace heliotrope::environment {

/// [km] The astronomical unit (IAU 2012, exact).
inline constexpr double kAuKm = 149597870.700;
/// [km] Mean radii (IAU WG on cartographic coordinates: the Moon's mean radius; the Earth's
/// equatorial radius) and gravitational parameters [km³/s²] (DE430).
inline constexpr double kMoonRadiusKm = 1737.4;
inline constexpr double kEarthRadiusKm = 6378.1366;
inline constexpr double kSunRadiusKm = 695700.0;  ///< IAU 2015 nominal solar radius
inline constexpr double kMoonMuKm3S2 = 4902.800066;
inline constexpr double kEarthMuKm3S2 = 398600.435436;

enum class Body : unsigned char { kNone, kMoon, kEarth };

/// "none", "moon", "earth".
std::string_view BodyName(Body body);

/// The orbit and the epoch (config table [orbit]). Elements are classical, osculating at the
/// epoch, in the central body's inertial frame with ICRF axes.
struct OrbitParams {
  std::string central_body = "none";            ///< "none", "moon" or "earth"
  std::string epoch_utc = "2023-08-21T12:00:00Z";  ///< ISO 8601 UTC of the elements
  double epoch_offset_s = 0.0;  ///< [s] the run starts this long after epoch_utc (the
                                ///< campaign disperses it); the elements stay at epoch_utc
  double semi_major_axis_km = 1837.4;  ///< [km] default: 100 km above the Moon's mean radius
  double eccentricity = 0.0;           ///< [-] 0 <= e < 1
  double inclination_rad = DegToRad(90.0);  ///< [rad]
  double raan_rad = 0.0;                    ///< [rad] right ascension of the ascending node
  double arg_periapsis_rad = 0.0;           ///< [rad]
  double true_anomaly_rad = 0.0;            ///< [rad] at epoch_utc
  /// What the flight software knows: true, the Sun's distance from an onboard ephemeris, by
  /// which it rescales the currents to 1 AU; false, nothing (it reads them as if at 1 AU).
  /// It never knows the shadow: a penumbra dims the currents unannounced.
  bool onboard_sun_distance = true;
};

/// The central body named by `params.central_body`; throws ParameterError for another name.
Body CentralBody(const OrbitParams& params);

/// The environment at one instant.
struct SunSample {
  Eigen::Vector3d sun_N = Eigen::Vector3d::UnitX();  ///< [-] unit: the Sun from the spacecraft
  double distance_au = 1.0;  ///< [AU] spacecraft to Sun
  double fraction = 1.0;     ///< [-] visible fraction of the solar disc, 0 (umbra) .. 1
  Body occulting = Body::kNone;  ///< which body hides part of the disc (kNone when fraction = 1)
  Eigen::Vector3d r_N_km = Eigen::Vector3d::Zero();  ///< [km] spacecraft from the central body
  /// [km] the Moon's and the Earth's centres from the spacecraft (zero: not known, as in a
  /// scripted environment; the reflected light of docs/albedo.md then leaves that body out)
  Eigen::Vector3d moon_km = Eigen::Vector3d::Zero();
  Eigen::Vector3d earth_km = Eigen::Vector3d::Zero();
};

/// [-] What the cells' currents scale by: the visible fraction × (1 AU / r)².
inline double IrradianceScale(const SunSample& sample) {
  return sample.fraction / (sample.distance_au * sample.distance_au);
}

/// The environment along one run: immutable once built, shared by the runs and threads that
/// fly the same orbit and epoch. At() is pure, allocation-free and never fails for
/// 0 <= t_s <= the duration it was built for (beyond it, it extrapolates the last interval).
class Environment {
 public:
  virtual ~Environment() = default;
  /// [s] `t_s` after the run's start (epoch_utc + epoch_offset_s).
  virtual SunSample At(double t_s) const = 0;
};

/// Throws ParameterError naming the key's member ("orbit.eccentricity"), its value and what
/// is allowed, for orbit parameters that cannot be flown: an unknown central body, an epoch
/// that is not ISO 8601 UTC in 1900..2100, a periapsis below the central body's surface, an
/// eccentricity outside [0, 1), non-finite angles.
void ValidateOrbitParams(const OrbitParams& params);

/// The environment of `params` over [0, duration_s], or nullptr for central_body "none".
/// Validates first (ValidateOrbitParams). Evaluates the ephemeris sparsely over the duration
/// (docs/environment.md gives the interpolation error); the orbit is exact (Kepler).
std::shared_ptr<const Environment> MakeEnvironment(const OrbitParams& params, double duration_s);

/// MakeEnvironment without its validation, for a caller that has just validated `params`
/// (sim::SpacecraftModel: its ValidateScenario calls ValidateOrbitParams), so that a case's
/// orbit is checked once.
/// \warning Precondition: ValidateOrbitParams(params) returns. Outside it the environment is
/// unspecified (an eccentricity >= 1 or a periapsis inside the body gives NaN or nonsense);
/// a caller that has not validated calls MakeEnvironment.
std::shared_ptr<const Environment> MakeEnvironmentUnchecked(const OrbitParams& params,
                                                            double duration_s);

}  // namespace heliotrope::environment

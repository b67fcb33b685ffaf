#pragma once
/// How much of the Sun's disc a spherical body hides (docs/environment.md, "Eclipse"). The
/// Sun and the body are seen as discs of angular radii asin(R / d); the hidden part is the
/// overlap of the two discs, by the closed form of two circular segments, taken in the plane
/// of the sky (the Sun's disc is 0.27° across, so the flat-sky error is of the order of the
/// Sun's angular radius times the occulted fraction's slope: below 0.5 % of the fraction).
/// The contacts are exact for spheres: the conical umbra (the body's disc covers the Sun's:
/// fraction 0), the penumbra (0 < fraction < 1) and the annular case (the body's disc inside
/// the Sun's: fraction 1 - (r_body / r_sun)²).

#include <Eigen/Core>

#include "heliotrope/environment/environment.h"

namespace heliotrope::environment {

/// [rad²] The area of overlap of two discs in a plane, of radii `r1`, `r2` >= 0 with centres
/// `separation` >= 0 apart (any units: the result is in their square). Never NaN: the acos
/// arguments are clamped, tangency and containment are exact.
double DiscOverlapArea(double r1, double r2, double separation);

/// [-] The visible fraction of the Sun's disc, of angular radius `sun_radius_rad`, behind a
/// disc of angular radius `body_radius_rad` whose centre is `separation_rad` from the Sun's:
/// 1 - overlap / (π r_sun²), in [0, 1].
double VisibleFraction(double sun_radius_rad, double body_radius_rad, double separation_rad);

/// [-] The visible fraction of a sphere's disc seen from a point — of radius `disc_radius_km` at
/// `disc_km` — behind another, of radius `body_radius_km` at `body_km` (all [km] from the point,
/// any frame): the Sun behind the Moon, or the Earth behind it seen from lunar orbit. A body
/// farther than the disc hides nothing. The point must be outside both (an orbit's periapsis
/// is checked above the surface, ValidateOrbitParams); inside, a disc is taken as a
/// hemisphere's and the fraction stays finite. Decided without an inverse trigonometric
/// function where the discs are apart or one hides the other whole.
double VisibleFraction(const Eigen::Vector3d& disc_km, double disc_radius_km,
                       const Eigen::Vector3d& body_km, double body_radius_km);

/// [-] The visible fraction of the Sun's disc seen from a point, for the Sun at `sun_km` and
/// a sphere of radius `body_radius_km` at `body_km`: the one above with the Sun's radius.
double VisibleFraction(const Eigen::Vector3d& sun_km, const Eigen::Vector3d& body_km,
                       double body_radius_km);

/// The fraction and the body that hides more of the Sun.
struct Occultation {
  double fraction = 1.0;         ///< [-] visible fraction of the solar disc
  Body occulting = Body::kNone;  ///< kNone when fraction = 1
};

/// Both the Moon and the Earth can hide the Sun (whichever is the central body); each is
/// evaluated and the one that hides more is reported. Both at once (a solar eclipse on the
/// Earth seen from a spacecraft also in the Moon's or the Earth's shadow) would need the
/// three-disc overlap; it is neglected (the fraction is then that of the deeper one alone).
/// Vectors [km] from the spacecraft.
Occultation Occult(const Eigen::Vector3d& sun_km, const Eigen::Vector3d& moon_km,
                   const Eigen::Vector3d& earth_km);

}  // namespace heliotrope::environment

#include "heliotrope/environment/eclipse.h"

#include <algorithm>
#include <cmath>

#include "heliotrope/math/angles.h"

namespace heliotrope::environment {
namespace {

// [rad] The half-angle, at the centre of the disc of radius `r`, of the chord where a disc of
// radius `other` with its centre `d` away cuts it: the law of cosines, with d² - other²
// written as (d - other)(d + other) so that it keeps its digits when d is close to other.
double HalfAngle(double r, double other, double d) {
  const double c = ((d - other) * (d + other) + r * r) / (2.0 * d * r);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

// [r²] The circular segment of a disc of radius r cut by a chord of half-angle phi.
double Segment(double r, double phi) { return 0.5 * r * r * (2.0 * phi - std::sin(2.0 * phi)); }

}  // namespace

double DiscOverlapArea(double r1, double r2, double separation) {
  const double small = std::min(r1, r2), large = std::max(r1, r2);
  if (separation >= r1 + r2 || small <= 0.0) return 0.0;     // apart, or tangent outside
  if (separation <= large - small) return kPi * small * small;  // one inside the other
  return Segment(r1, HalfAngle(r1, r2, separation)) + Segment(r2, HalfAngle(r2, r1, separation));
}

double VisibleFraction(double sun_radius_rad, double body_radius_rad, double separation_rad) {
  const double sun_area = kPi * sun_radius_rad * sun_radius_rad;
  if (!(sun_area > 0.0)) return 1.0;
  const double overlap = DiscOverlapArea(sun_radius_rad, body_radius_rad, separation_rad);
  return std::clamp(1.0 - overlap / sun_area, 0.0, 1.0);
}

double VisibleFraction(const Eigen::Vector3d& sun_km, const Eigen::Vector3d& body_km,
                       double body_radius_km) {
  return VisibleFraction(sun_km, kSunRadiusKm, body_km, body_radius_km);
}

double VisibleFraction(const Eigen::Vector3d& disc_km, double disc_radius_km,
                       const Eigen::Vector3d& body_km, double body_radius_km) {
  const double disc_d = disc_km.norm(), body_d = body_km.norm();
  if (!(body_d < disc_d)) return 1.0;  // behind the disc (or a degenerate input)
  const double sin_disc = std::min(disc_radius_km / disc_d, 1.0);
  const double sin_body = std::min(body_radius_km / body_d, 1.0);
  // Most of the time the discs are apart: c >= r_disc + r_body, i.e. cos c <= cos(r_disc +
  // r_body) (both angles in [0, π]), decided without an inverse trigonometric function; the
  // full overlap is computed only in the penumbra and the annular phase.
  const double cos_sum = std::sqrt((1.0 - sin_disc) * (1.0 + sin_disc)) *
                             std::sqrt((1.0 - sin_body) * (1.0 + sin_body)) -
                         sin_disc * sin_body;
  const double cos_c_d = disc_km.dot(body_km);  // cos c, times disc_d body_d
  if (cos_c_d <= cos_sum * disc_d * body_d) return 1.0;
  // ... and in the umbra: c <= r_body - r_disc (with r_body >= r_disc), cos c >= cos(r_body - r_disc).
  const double cos_difference = cos_sum + 2.0 * sin_disc * sin_body;
  if (sin_body >= sin_disc && cos_c_d >= cos_difference * disc_d * body_d) return 0.0;
  return VisibleFraction(std::asin(sin_disc), std::asin(sin_body), AngleBetween(disc_km, body_km));
}

Occultation Occult(const Eigen::Vector3d& sun_km, const Eigen::Vector3d& moon_km,
                   const Eigen::Vector3d& earth_km) {
  const double by_moon = VisibleFraction(sun_km, moon_km, kMoonRadiusKm);
  const double by_earth = VisibleFraction(sun_km, earth_km, kEarthRadiusKm);
  Occultation o;
  if (by_moon < 1.0 && by_moon <= by_earth) {
    o = {by_moon, Body::kMoon};
  } else if (by_earth < 1.0) {
    o = {by_earth, Body::kEarth};
  }
  return o;
}

}  // namespace heliotrope::environment

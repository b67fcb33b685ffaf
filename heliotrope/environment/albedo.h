#pragma once
/// Sunlight reflected by a planet or moon onto the four cells (docs/albedo.md).
///
/// The body is a sphere of uniform Lambertian reflectance ρ: a surface point lit at incidence
/// i has the radiance L = ρ E cos i / π, E the solar irradiance there. A cell answers to
/// light from a direction w as it answers to the Sun there, K(α(w)) cos ε_n(w) with the ε_PR
/// cut-off and the 90° limit (sensor::MeasureCurrents), so its current from the body is
///
///   i_n = I_max (ρ / π) ∫ cos i(w) K(α(w)) cos ε_n(w) dΩ(w)
///
/// over the directions w from the spacecraft that meet the lit surface. Approximations: the
/// Sun at infinity (every surface point lit from the same direction, at the spacecraft's
/// solar distance); a sphere, lit to its terminator and dark beyond it (no relief, no
/// shadows cast on it, no light reflected onto it by another body, no opposition surge).
///
/// The integral is taken over the body's surface in rings of equal central angle γ around
/// the sub-spacecraft point. On a ring every quantity the integrand depends on — cos i,
/// cos ε_n, cos α — is a + b cos φ + c sin φ in the ring's azimuth φ, so the arcs where the
/// surface is lit, where the face sees it and where the baffle shades it have closed-form
/// ends, and where K = 1 the ring's integral has a closed form too (elsewhere a Gauss rule
/// on the arc, where the integrand is smooth). Across the rings, the integral is cut where an
/// arc appears, vanishes or fills its ring (closed forms again), and each piece is
/// integrated by a Gauss rule in a variable that clusters the rings at the piece's ends,
/// where the arcs' lengths behave as square roots.

#include <Eigen/Core>

#include "heliotrope/environment/environment.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::environment {

/// The bodies' reflectances (config table [albedo]).
struct AlbedoParams {
  double moon = 0.12;   ///< [-] the Moon's Lambertian reflectance ρ, 0..1
  double earth = 0.30;  ///< [-] the Earth's, 0..1
};

/// ρ of `body` (kNone: 0).
double AlbedoOf(const AlbedoParams& params, Body body);

/// One geometry, in the sensor frame S.
struct AlbedoView {
  Eigen::Vector3d body_S = -Eigen::Vector3d::UnitX();  ///< [-] unit: spacecraft to the body's centre
  Eigen::Vector3d sun_S = Eigen::Vector3d::UnitX();    ///< [-] unit: spacecraft to the Sun
  double sin_angular_radius = 0.5;  ///< [-] R / d, the body's radius over its centre's distance: (0, 1)
};

/// The view of a body of radius `body_radius_km` whose centre is `distance_km` from the
/// spacecraft. Throws ParameterError naming the value unless 0 < radius < distance (the
/// spacecraft outside the body) and both are finite, and std::invalid_argument unless both
/// directions are finite and non-zero (they are normalised).
AlbedoView MakeAlbedoView(const Eigen::Vector3d& body_S, const Eigen::Vector3d& sun_S,
                          double body_radius_km, double distance_km);

/// The accuracy of ReflectedCurrents: Gauss points per piece across the rings and per arc
/// where the baffle shades the cell. The defaults meet 1 % of the current or 1e-5 I_max,
/// whichever is larger, for ρ ≤ 1 (docs/albedo.md gives the measured error); the reference
/// setting agrees with an independent adaptive integration to about 1e-7 I_max at ρ = 1.
struct AlbedoQuadrature {
  int ring_points = 8;  ///< 8, 16 or 32
  int arc_points = 6;   ///< 6, 12 or 16
};
inline constexpr AlbedoQuadrature kAlbedoReference{.ring_points = 32, .arc_points = 16};

/// [I_max] The four cells' currents from a body of albedo `albedo` (ρ, 0..1) lit by the Sun at
/// 1 AU: multiply by environment::IrradianceScale's (1 AU / r)² — not by the eclipse
/// fraction, since the body is lit where the spacecraft may be in its shadow. Zero where no
/// lit point is in a cell's view. Pure, allocation-free; `view` must be valid (MakeAlbedoView).
sensor::Currents ReflectedCurrents(const sensor::PyramidSensor& sensor, const AlbedoView& view,
                                   double albedo, const AlbedoQuadrature& quadrature = {});

/// [-] The lit fraction of the visible disc, by solid angle as seen from the spacecraft.
double LitVisibleFraction(const AlbedoView& view);

}  // namespace heliotrope::environment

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
#include <array>
#include <memory>
#include <optional>

#include "heliotrope/environment/environment.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::environment {

/// The bodies' reflectances (config table [albedo]).
struct AlbedoParams {
  /// The simulation adds the reflected light of the Moon and the Earth to the cells' currents
  /// wherever an orbit is set (without one there is no body to reflect)
  bool enabled = true;
  double moon = 0.12;   ///< [-] the Moon's Lambertian reflectance ρ, 0..1
  double earth = 0.30;  ///< [-] the Earth's, 0..1
  /// [rad] The simulation reuses its last currents while the geometry has moved by less
  /// than this since (ReflectedLightCache gives the rule and kReuseErrorPerDeg the error); 0:
  /// it integrates every control cycle. 0..1°.
  double update_rad = 0.0017453292519943296;  // 0.1°
  /// [I_max] The flight software reads a current below this as dark (0) before it estimates:
  /// set above the largest reflected current of the orbit, it keeps the lit body from being
  /// taken for the Sun (docs/albedo.md gives the orbit's figures). 0: off. 0..1.
  double fsw_dark_threshold = 0.0;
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
/// spacecraft outside the body) and both are finite, and std::invalid_argument naming the
/// direction unless both are finite and non-zero (they are normalised).
AlbedoView MakeAlbedoView(const Eigen::Vector3d& body_S, const Eigen::Vector3d& sun_S,
                          double body_radius_km, double distance_km);

/// The accuracy of ReflectedCurrents: Gauss points per piece across the rings and per arc
/// where the baffle shades the cell. The defaults meet 1 % of the current or 1e-5 I_max,
/// whichever is larger, for ρ ≤ 1 (docs/albedo.md gives the measured error); the reference
/// setting agrees with an independent adaptive integration to about 1e-7 I_max at ρ = 1.
struct AlbedoQuadrature {
  int ring_points = 8;  ///< 6, 8, 12, 16 or 32
  int arc_points = 6;   ///< 6, 8, 12, 16 or 32
};
inline constexpr AlbedoQuadrature kAlbedoReference{.ring_points = 32, .arc_points = 16};

/// [I_max] The four cells' currents from a body of albedo `albedo` (ρ, 0..1) lit by the Sun at
/// 1 AU: multiply by environment::IrradianceScale's (1 AU / r)² — not by the eclipse
/// fraction, since the body is lit where the spacecraft may be in its shadow. Zero where no
/// lit point is in a cell's view. Pure, allocation-free; `view` must be valid (MakeAlbedoView).
/// With the default quadrature and ρ (R/d)² ≤ kPointBodyMax the body is taken as a point
/// (PointBodyCurrents), within the same accuracy.
sensor::Currents ReflectedCurrents(const sensor::PyramidSensor& sensor, const AlbedoView& view,
                                   double albedo, const AlbedoQuadrature& quadrature = {});

/// [-] Up to this ρ (R/d)², ReflectedCurrents takes the body as a point: its error is then at
/// most 0.034 ρ (R/d)² I_max (measured: a face's cut-off across the small disc), below the
/// accuracy floor of 1e-5 I_max. The Earth seen from the Moon (0.3 × 2.75e-4) is one.
inline constexpr double kPointBodyMax = 2e-4;

/// [I_max] A far body as a point at its centre's direction, the flux of Lambert's sphere at the
/// phase angle g (cos g = −sun·body), (2/3) ρ (R/d)² (sin g + (π − g) cos g) / π, times the
/// cell's answer to the Sun there; exactly 0 where NothingLitInView.
sensor::Currents PointBodyCurrents(const sensor::PyramidSensor& sensor, const AlbedoView& view,
                                   double albedo);

/// [sr] The moments V_n = ∫ n_P(w) K(α(w)) cos ε_n(w) dΩ(w) over the whole visible disc, n_P
/// the unit surface normal (in S) where the ray w meets the body. Where the Sun lights the
/// whole visible disc (the Sun within 90° − γ_m of the zenith, cos γ_m = R/d, FullyLit),
/// cos i = n_P · s, so that ReflectedCurrents is I_max (ρ/π) s · V_n: the moments depend on the
/// body's direction and size alone, and one set serves every Sun. Pure, allocation-free.
std::array<Eigen::Vector3d, 4> FullyLitMoments(const sensor::PyramidSensor& sensor,
                                               const Eigen::Vector3d& body_S,
                                               double sin_angular_radius,
                                               const AlbedoQuadrature& quadrature = {});

/// [sr] The moments over the part of the visible disc that the Sun at `sun_S` (unit) lights:
/// ReflectedCurrents for that Sun is I_max (ρ/π) sun_S · M_n. For a Sun s near `sun_S`, s · M_n
/// is ReflectedCurrents for s but for the sliver of surface between the two terminators, where
/// |cos i| is at most the angle between the Suns: its error is second order in that angle
/// (kSunOffsetErrorPerDeg2), the first-order change being exactly (s − sun_S) · M_n, since cos i
/// vanishes on the terminator. FullyLitMoments where sun_S lights the whole visible disc. Pure,
/// allocation-free.
std::array<Eigen::Vector3d, 4> LitMoments(const sensor::PyramidSensor& sensor,
                                          const Eigen::Vector3d& body_S,
                                          double sin_angular_radius, const Eigen::Vector3d& sun_S,
                                          const AlbedoQuadrature& quadrature = {});

/// [-] Up to this ρ ReflectedLightTable's first grid meets the accuracy of ReflectedCurrents, and
/// its second that plus kSunOffsetErrorPerDeg2 (the error grows with ρ; at ρ = 1 the first
/// reaches 1.12 × the bound, 30 km above the Moon); ReflectedLightCache integrates above it.
inline constexpr double kTableAlbedoMax = 0.5;

/// The Sun lights every point of the body that the spacecraft sees: s · (−body) ≥ √(1 − k²).
bool FullyLit(const AlbedoView& view);

/// [rad] Up to this angle of the Sun from the boresight (+X), ReflectedLightTable serves any
/// view, lit to the terminator or fully, from the moments of the part that a Sun on the
/// boresight lights: the constant solar orientation holds the Sun there. 1°.
inline constexpr double kBoresightSunMaxRad = 0.017453292519943295;

/// [-] ReflectedLightTable serves a Sun near the boresight only up to this R/d (the Moon from
/// 54 km, the Earth from 197 km): closer, the terminator crosses the near surface too fast
/// for 1° nodes (at 20 km it misses the accuracy by 10 times).
inline constexpr double kBoresightSunMaxSinRadius = 0.97;

/// [I_max per degree², per unit ρ] What answering for a Sun s from the moments of a Sun s₀ adds
/// (LitMoments): s · M_n(s₀) is within 1 % plus this × ρ × (the angle between the Suns in
/// degrees)² of the integration for s, up to 2° apart, from 50 km to 100,000 km above the Moon
/// (a property test; it passes at half this). ReflectedLightTable's second grid, interpolated,
/// stays within 1 % or 1e-5 I_max plus this at ρ ≤ kTableAlbedoMax, from 54 km to 10,000 km
/// (another). At kBoresightSunMaxRad and the Moon's ρ, 3.6e-4 I_max.
inline constexpr double kSunOffsetErrorPerDeg2 = 0.003;

/// Two grids of moments over the body's directions in S, for one R/d: FullyLitMoments, and
/// LitMoments for the Sun on the boresight; with bicubic (Catmull–Rom) interpolation between the
/// nodes: at 1° spacing the first within the accuracy of ReflectedCurrents, the second within
/// that plus kSunOffsetErrorPerDeg2 for the Sun's angle from the boresight (docs/albedo.md). A node is
/// filled the first time a lookup needs it and kept, so a run pays only for the directions it
/// visits: integrated at azimuths 0° to 45°, elsewhere taken from the pyramid's symmetry (a
/// quarter turn about the boresight or a mirror between neighbouring faces takes the faces onto
/// one another, and the boresight onto itself); lookups may run on any number of threads at
/// once (a node being integrated by one thread is integrated again, not waited for, by
/// another). Allocation-free after construction.
class ReflectedLightTable {
 public:
  ReflectedLightTable(const sensor::PyramidSensor& sensor, double sin_angular_radius);
  ~ReflectedLightTable();
  ReflectedLightTable(const ReflectedLightTable&) = delete;
  ReflectedLightTable& operator=(const ReflectedLightTable&) = delete;

  double sin_angular_radius() const { return k_; }
  /// ReflectedCurrents for a view of this table's R/d that a grid serves: fully lit (FullyLit),
  /// from the first grid; else the Sun within kBoresightSunMaxRad of the boresight and R/d at
  /// most kBoresightSunMaxSinRadius, from the second; else none. Interpolated.
  std::optional<sensor::Currents> Currents(const AlbedoView& view, double albedo) const;
  /// ReflectedCurrents for a fully lit view (FullyLit) of this table's R/d, interpolated.
  sensor::Currents FullyLitCurrents(const AlbedoView& view, double albedo) const;
  /// ReflectedCurrents for a view of this table's R/d from the boresight Sun's moments,
  /// interpolated: within kSunOffsetErrorPerDeg2 of it for a Sun near the boresight.
  sensor::Currents BoresightSunCurrents(const AlbedoView& view, double albedo) const;
  /// The moments at `body_S` (unit), interpolated: FullyLitMoments, or with `boresight_sun`
  /// LitMoments for the Sun on the boresight.
  std::array<Eigen::Vector3d, 4> Moments(const Eigen::Vector3d& body_S,
                                         bool boresight_sun = false) const;
  long nodes_integrated() const;  ///< filled by integration so far, both grids (the lazy filling)
  const sensor::PyramidSensor& sensor() const { return sensor_; }

 private:
  struct Nodes;
  std::array<double, 12> NodeAt(int grid, int i, int j) const;
  sensor::Currents CurrentsFrom(const AlbedoView& view, double albedo, bool boresight_sun) const;
  sensor::PyramidSensor sensor_;
  double k_;
  std::array<std::unique_ptr<Nodes>, 2> nodes_;  // FullyLitMoments, LitMoments of the boresight Sun
};

/// The table of `sensor` and `sin_angular_radius`, shared by every caller that asks for the same
/// pair in this process (a campaign's cases and threads fill one table).
std::shared_ptr<const ReflectedLightTable> SharedReflectedLightTable(
    const sensor::PyramidSensor& sensor, double sin_angular_radius);

/// [I_max per degree, per unit ρ] What reusing an integration adds to the error: within the
/// moves ReflectedLightCache accepts for an `update_rad`, the currents stay within 1 % plus this
/// × ρ × update (in degrees) of the integrated ones, from 50 km to 100,000 km above the Moon
/// (worst found by a search, 0.0292 for a common turn and 0.0184 for independent ones:
/// docs/albedo.md). Near the limb at grazing incidence the currents change fastest.
inline constexpr double kReuseErrorPerDeg = 0.04;

/// How much farther than `update_rad` ReflectedLightCache lets the body's and the Sun's
/// directions turn together (as they do when the spacecraft rotates): a common turn moves the
/// currents about a quarter as fast as turns of one direction alone.
inline constexpr double kCommonTurnAllowance = 4.0;

/// ReflectedCurrents along a trajectory, computed anew only when the geometry has moved: the
/// last currents are reused while the body's angular radius asin(R/d) is within `update_rad`
/// of its own then, and either
///   - the body's and the Sun's directions have each turned by at most `update_rad`, or
///   - the angle between them is within `update_rad` of its own and one rotation of at most
///     kCommonTurnAllowance × `update_rad` takes the body's direction, and the plane of the two,
///     to where they are now (the spacecraft has turned, the geometry has not).
/// Reusing adds at most kReuseErrorPerDeg (docs/albedo.md). Computed anew, the currents come
/// from `table` (optional) where it is for the view's R/d and serves the view (fully lit, or
/// the Sun near the boresight: ReflectedLightTable::Currents), and from the integration
/// elsewhere; where no lit point is in view (NothingLitInView) they are 0, exactly, whatever
/// was computed before. One per run and body: the sensor, the albedo and the quadrature must
/// stay those of the first call. Deterministic and allocation-free.
class ReflectedLightCache {
 public:
  explicit ReflectedLightCache(double update_rad = 0.0,
                               std::shared_ptr<const ReflectedLightTable> table = nullptr);
  sensor::Currents At(const sensor::PyramidSensor& sensor, const AlbedoView& view,
                             double albedo, const AlbedoQuadrature& quadrature = {});
  long integrations() const { return integrations_; }  ///< calls that integrated
  long lookups() const { return lookups_; }  ///< calls that looked the table up
  long unlit() const { return unlit_; }  ///< calls with no lit point in view (NothingLitInView): 0
  long reuses() const { return calls_ - integrations_ - lookups_ - unlit_; }
  long calls() const { return calls_; }

 private:
  bool Reusable(const AlbedoView& view) const;

  double cos_update_, update_rad_, min_common_trace_;
  std::shared_ptr<const ReflectedLightTable> table_;
  AlbedoView last_;
  // Where the last computed view's rule reaches: R/d, and the cosine of the angle between the
  // body and the Sun; that view's frame (body, the Sun's direction across it, their cross
  // product; `last_frame_ok_`: the Sun not along the body's direction, where the plane of the
  // two is undefined).
  double min_sin_radius_ = 0.0, max_sin_radius_ = 0.0, min_cos_apart_ = 0.0, max_cos_apart_ = 0.0;
  Eigen::Matrix3d last_frame_ = Eigen::Matrix3d::Identity();
  bool last_frame_ok_ = false;
  sensor::Currents currents_{0.0, 0.0, 0.0, 0.0};
  long integrations_ = 0, lookups_ = 0, unlit_ = 0, calls_ = 0;
};

/// No lit point of the body is in the sensor's view, so that ReflectedCurrents is exactly 0
/// (PointBodyCurrents too, whose phase law would otherwise leave a trace of light at g near π): the
/// Sun is behind the body's disc (sun · body ≥ √(1 − k²), k = R/d: the Sun lights no point the
/// spacecraft sees), or the whole disc is behind the sensor (body · X ≤ −k).
bool NothingLitInView(const AlbedoView& view);

/// [-] The lit fraction of the visible disc, by solid angle as seen from the spacecraft.
double LitVisibleFraction(const AlbedoView& view);

}  // namespace heliotrope::environment

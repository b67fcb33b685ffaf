#include "heliotrope/environment/albedo.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/quadrature.h"

namespace heliotrope::environment {
namespace {

// a0 + a1 cos φ + a2 sin φ: how cos i, cos ε_n and cos α vary around one ring, and the
// azimuth `centre` = atan2(a2, a1) where it peaks. The centre is the same on every ring for a
// given direction (Axis), so it is computed once per integration, not per ring.
struct Harmonic {
  double a0, a1, a2, centre;
  double At(double cos_phi, double sin_phi) const { return a0 + a1 * cos_phi + a2 * sin_phi; }
};

// A direction's components along the rings' frame (u, e1, e2), and its azimuth around u:
// every ring's harmonic for it has a1, a2 ∝ (v1, v2) with a positive factor, so this centre.
struct Axis {
  Eigen::Vector3d v;
  double centre;
};

// A point on the ring: its azimuth φ and cos φ, sin φ.
struct Azimuth {
  double phi, c, s;
};

// Where a Harmonic exceeds a level: nowhere, everywhere, or on the arc from `lo` to `hi`
// (centre ∓ half, in [−2π, 2π]), with the ends' cosines and sines from the centre's and the
// half-width's without further trigonometry.
struct Arc {
  enum Kind { kNone, kAll, kPart } kind;
  Azimuth lo{}, hi{};
  // Whether the arc holds the azimuth `phi` (−π..π). IntegrateDisc asks it of the middles of
  // the pieces between the arcs' ends, which lie inside or outside by half a piece at least.
  bool Contains(double phi) const {
    if (kind != kPart) return kind == kAll;
    double from_lo = phi - lo.phi;
    while (from_lo < 0.0) from_lo += kTwoPi;
    while (from_lo >= kTwoPi) from_lo -= kTwoPi;
    return from_lo < hi.phi - lo.phi;
  }
};

Arc Above(const Harmonic& h, double level) {
  const double amplitude = std::sqrt(h.a1 * h.a1 + h.a2 * h.a2);
  if (!(amplitude > 0.0)) return {h.a0 > level ? Arc::kAll : Arc::kNone};
  const double q = (level - h.a0) / amplitude;
  if (q <= -1.0) return {Arc::kAll};
  if (q >= 1.0) return {Arc::kNone};
  const double centre = h.centre, half = std::acos(q);
  const double cc = h.a1 / amplitude, sc = h.a2 / amplitude, ch = q, sh = std::sqrt((1.0 - q) * (1.0 + q));
  return {Arc::kPart,
          {centre - half, cc * ch + sc * sh, sc * ch - cc * sh},
          {centre + half, cc * ch - sc * sh, sc * ch + cc * sh}};
}

// ∫ a(φ) b(φ) dφ for two harmonics: the antiderivative at the point `p`.
double ProductAntiderivative(const Harmonic& a, const Harmonic& b, const Azimuth& p) {
  return a.a0 * b.a0 * p.phi + (a.a0 * b.a1 + a.a1 * b.a0) * p.s -
         (a.a0 * b.a2 + a.a2 * b.a0) * p.c + 0.5 * (a.a1 * b.a1 + a.a2 * b.a2) * p.phi +
         0.5 * (a.a1 * b.a1 - a.a2 * b.a2) * p.s * p.c + 0.5 * (a.a1 * b.a2 + a.a2 * b.a1) * p.s * p.s;
}

// The ends of the arcs on one ring, sorted, from −π to π: between two neighbours every
// condition (lit, in the face's view, shaded or not) holds or fails throughout.
class Cuts {
 public:
  Cuts() { Add({-kPi, -1.0, 0.0}), Add({kPi, -1.0, 0.0}); }
  void Add(const Arc& arc) {
    if (arc.kind == Arc::kPart) Add(Wrapped(arc.lo)), Add(Wrapped(arc.hi));
  }
  void Sort() {
    std::sort(cuts_.begin(), cuts_.begin() + size_,
              [](const Azimuth& a, const Azimuth& b) { return a.phi < b.phi; });
  }
  // Add to sorted cuts, keeping them sorted.
  void Insert(const Arc& arc) {
    if (arc.kind != Arc::kPart) return;
    for (const Azimuth& end : {Wrapped(arc.lo), Wrapped(arc.hi)}) {
      int i = size_++;
      for (; i > 0 && cuts_[i - 1].phi > end.phi; --i) cuts_[i] = cuts_[i - 1];
      cuts_[i] = end;
    }
  }
  int size() const { return size_; }
  const Azimuth& operator[](int i) const { return cuts_[i]; }

 private:
  static Azimuth Wrapped(Azimuth a) {
    if (a.phi < -kPi) a.phi += kTwoPi;
    if (a.phi > kPi) a.phi -= kTwoPi;
    return a;
  }
  void Add(const Azimuth& a) { cuts_[size_++] = a; }
  std::array<Azimuth, 10> cuts_{};
  int size_ = 0;
};

// The middle of the arc from `a` to `b` (0 < b.phi − a.phi ≤ 2π), as a direction: the
// bisector of the two ends, turned over when the arc is longer than π.
Azimuth Middle(const Azimuth& a, const Azimuth& b) {
  double c = a.c + b.c, s = a.s + b.s;
  const double norm2 = c * c + s * s;
  if (norm2 < 1e-12) {  // the ends opposite: the arc is π long, its middle a quarter on
    c = -a.s, s = a.c;
  } else {
    const double scale = (b.phi - a.phi > kPi ? -1.0 : 1.0) / std::sqrt(norm2);
    c *= scale, s *= scale;
  }
  return {0.5 * (a.phi + b.phi), c, s};
}

// A Gauss rule on [−1, 1], with ForEachRing's map at its nodes: τ = π (x + 1) / 2, cos τ and
// (π/2) sin τ times the weight.
struct Rule {
  const double* nodes;
  const double* weights;
  const double* cos_tau;
  const double* ring_weights;
  int size;
};

template <int N>
struct RingMap {
  std::array<double, N> cos_tau{}, ring_weights{};
  static const RingMap& Get() {
    static const RingMap map = [] {
      const auto& rule = GaussLegendre<N>::Get();
      RingMap m;
      for (int i = 0; i < N; ++i) {
        const double tau = kHalfPi * (rule.nodes[i] + 1.0);
        m.cos_tau[i] = std::cos(tau);
        m.ring_weights[i] = std::sin(tau) * kHalfPi * rule.weights[i];
      }
      return m;
    }();
    return map;
  }
};

template <int N>
Rule RuleOf() {
  const auto& rule = GaussLegendre<N>::Get();
  const auto& map = RingMap<N>::Get();
  return {rule.nodes.data(), rule.weights.data(), map.cos_tau.data(), map.ring_weights.data(), N};
}

// The Gauss rule of `points` points for AlbedoQuadrature's member `member`.
Rule GaussRule(int points, const char* member) {
  switch (points) {
    case 6: return RuleOf<6>();
    case 8: return RuleOf<8>();
    case 12: return RuleOf<12>();
    case 16: return RuleOf<16>();
    case 32: return RuleOf<32>();
  }
  throw std::invalid_argument(
      fmt::format("AlbedoQuadrature::{} = {}: use 6, 8, 12, 16 or 32", member, points));
}

// The body's rings around the sub-spacecraft point, with d = 1 and R = k: the ring seen at the
// angle θ from the nadir (0 ≤ θ ≤ θ_m = asin k, the limb) is at the central angle γ with
// sin(θ + γ) = sin θ / k. The integral runs over θ, where dΩ = sin θ dθ dφ: from a low orbit
// the surface is seen at grazing angles over most of the disc, and θ spreads the rings over
// it evenly where γ would crowd them near the sub-spacecraft point.
struct Rings {
  double k;        // R / d
  double theta_m;  // the limb's angle from the nadir: asin k
  explicit Rings(double sin_angular_radius) : k(sin_angular_radius), theta_m(std::asin(k)) {}

  // The ring at the central angle γ is seen at tan θ = k sin γ / (1 − k cos γ); 0 < γ < γ_m
  // (cos γ_m = k, the limb); beyond the limb no ring is seen: the limb's θ_m.
  double ThetaOfGamma(double gamma) const {
    if (!(k * std::cos(gamma) > k * k)) return theta_m;
    return std::atan2(k * std::sin(gamma), 1.0 - k * std::cos(gamma));
  }
};

// The angles θ where a ring becomes wholly lit or wholly dark: the rings at γ < 90° − ψ (ψ
// the Sun's angle from the zenith) are wholly lit, those at γ < ψ − 90° wholly dark.
template <typename Add>
void AddTerminatorBreaks(const Rings& rings, double sun_zenith, Add&& add) {
  for (double gamma : {kHalfPi - sun_zenith, sun_zenith - kHalfPi}) {
    if (gamma > 0.0) add(rings.ThetaOfGamma(gamma));
  }
}

// The angles θ where one of the conditions a · w > cos η (the direction w within η of the
// unit axis a) starts or stops holding on a whole ring: the ring's cone of directions, of
// half-angle θ around the nadir, touches the cone of half-angle η around a.
template <typename Add>
void AddConeBreaks(const Eigen::Vector3d& axis, const Eigen::Vector3d& nadir, double eta,
                   Add&& add) {
  const double apart = AngleBetween(axis, nadir);
  for (double theta : {eta - apart, apart - eta, apart + eta, kTwoPi - apart - eta}) add(theta);
}

// The integration over [0, θ_m] cut at the sorted `breaks`, each piece by `rule` in τ with
// θ = θ_a + (θ_b − θ_a)(1 − cos τ)/2, 0 ≤ τ ≤ π, which turns the square-root behaviour at a
// piece's ends (an arc opening, the limb) into a smooth one: f(θ, dθ) for each point.
template <typename F>
void ForEachRing(const double* breaks, int count, const Rule& rule, F&& f) {
  for (int b = 0; b + 1 < count; ++b) {
    const double lo = breaks[b], span = breaks[b + 1] - breaks[b];
    if (!(span > 0.0)) continue;
    for (int i = 0; i < rule.size; ++i) {
      f(lo + 0.5 * span * (1.0 - rule.cos_tau[i]), 0.5 * span * rule.ring_weights[i]);
    }
  }
}

// One ring: cos γ and sin γ of its central angle, its distance r and sin θ (dΩ = sin θ dθ dφ).
// With A = θ + γ: sin A = sin θ / k, cos A = √(k² − sin² θ) / k, r = cos θ − k cos A (the
// ray's near intersection), sin γ = sin θ · r / k (the law of sines).
struct Ring {
  double x, y, r, sin_theta;
  Ring(const Rings& rings, double theta) {
    const double k = rings.k, st = std::sin(theta), ct = std::cos(theta);
    const double k_cos_a = std::sqrt(std::max(0.0, (k - st) * (k + st)));
    sin_theta = st;
    r = ct - k_cos_a;
    x = (ct * k_cos_a + st * st) / k;
    y = st * r / k;
  }
  // a · w around the ring, for the direction w = (k n_P − u) / r to the surface point.
  Harmonic Along(double k, const Axis& a) const {
    const double scale = k * y / r;
    return {(k * x - 1.0) * a.v.x() / r, scale * a.v.y(), scale * a.v.z(), a.centre};
  }
  // a · n_P around the ring, n_P = x u + y (cos φ e1 + sin φ e2) the surface normal.
  Harmonic Normal(const Axis& a) const { return {x * a.v.x(), y * a.v.y(), y * a.v.z(), a.centre}; }
};

// Values at a Gauss rule's points (at most 32: GaussRule), without allocating.
using Points = Eigen::Array<double, Eigen::Dynamic, 1, 0, 32, 1>;

// The integral of ∫ light_c(w) K(α(w)) cos ε_n(w) dΩ over the visible disc, for C light
// components at once: each is a + b cos φ + c sin φ on a ring, taken where the ring is lit.
// ReflectedCurrents has C = 1, cos i, lit to the terminator; LitMoments C = 3, the components
// of the surface normal in S, lit to the terminator or over the whole disc.
// `make_light(axis_of)` is called once, with the function that gives a direction's Axis, and
// returns the function that gives a ring's harmonics, cos i there and its lit arc (where
// cos i > 0); `light_breaks` adds the angles θ where a ring's lit arc appears, vanishes or
// fills it.
template <int C>
struct RingLight {
  std::array<Harmonic, C> h;
  Harmonic cos_i;
  Arc lit;
};
template <int C>
using FaceSums = std::array<std::array<double, C>, 4>;

template <int C, typename MakeLight, typename LightBreaks>
FaceSums<C> IntegrateDisc(const sensor::PyramidSensor& sensor, const Eigen::Vector3d& nadir,
                          double sin_angular_radius, const AlbedoQuadrature& quadrature,
                          MakeLight&& make_light, LightBreaks&& light_breaks) {
  const Rule ring_rule = GaussRule(quadrature.ring_points, "ring_points");
  const Rule arc_rule = GaussRule(quadrature.arc_points, "arc_points");
  const Eigen::Map<const Eigen::ArrayXd> arc_nodes(arc_rule.nodes, arc_rule.size),
      arc_weights(arc_rule.weights, arc_rule.size);
  FaceSums<C> sums{};
  const Rings rings(sin_angular_radius);
  const Eigen::Vector3d u = -nadir;  // zenith at the sub-spacecraft point
  const Eigen::Vector3d boresight = Eigen::Vector3d::UnitX();
  // The disc beyond 90° + θ_m from the boresight is behind the sensor.
  if (AngleBetween(boresight, nadir) >= kHalfPi + rings.theta_m) return sums;
  const double eps_pr = sensor.params().eps_pr, alpha_m = sensor.params().alpha_m;
  const double cos_eps_pr = sensor.cos_eps_pr(), cos_alpha_m = std::cos(alpha_m);
  const double tan_beta = std::tan(sensor.params().beta);
  const double k_numerator = 1.0 + tan_beta * std::tan(alpha_m);

  std::array<bool, 4> sees{};
  std::array<double, 32> breaks{};
  int count = 0;
  auto add = [&](double theta) {
    if (theta > 0.0 && theta < rings.theta_m) breaks[count++] = theta;
  };
  breaks[count++] = 0.0;
  breaks[count++] = rings.theta_m;
  light_breaks(rings, add);
  AddConeBreaks(boresight, nadir, kHalfPi, add);
  AddConeBreaks(boresight, nadir, alpha_m, add);
  bool any = false;
  for (int n = 0; n < 4; ++n) {
    sees[n] = AngleBetween(sensor.normals()[n], nadir) < eps_pr + rings.theta_m;
    if (sees[n]) AddConeBreaks(sensor.normals()[n], nadir, eps_pr, add), any = true;
  }
  if (!any) return sums;
  std::sort(breaks.begin(), breaks.begin() + count);

  // Components along (u, e1, e2), the ring's frame: n_P = cos γ u + sin γ (cos φ e1 + sin φ e2).
  const Eigen::Vector3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  auto axis_of = [&](const Eigen::Vector3d& v) {
    const Eigen::Vector3d c(v.dot(u), v.dot(e1), v.dot(e2));
    return Axis{c, std::atan2(c.z(), c.y())};
  };
  const Axis x_axis = axis_of(boresight);
  std::array<Axis, 4> normal;
  for (int n = 0; n < 4; ++n) normal[n] = axis_of(sensor.normals()[n]);
  const auto light = make_light(axis_of);
  const double k = rings.k;

  ForEachRing(breaks.data(), count, ring_rule, [&](double theta, double d_theta) {
    const Ring ring(rings, theta);
    const RingLight<C> lit = light(ring);
    if (lit.lit.kind == Arc::kNone) return;
    const Harmonic cos_alpha = ring.Along(k, x_axis);
    const Arc in_view = Above(cos_alpha, 0.0);
    if (in_view.kind == Arc::kNone) return;
    const Arc unshaded = Above(cos_alpha, cos_alpha_m);
    const double weight = ring.sin_theta * d_theta;
    Cuts shared;  // the ends of the lit, in-view and unshaded arcs: they cut every face's arc
    shared.Add(lit.lit), shared.Add(in_view), shared.Add(unshaded);
    shared.Sort();
    for (int n = 0; n < 4; ++n) {
      if (!sees[n]) continue;
      const Harmonic cos_eps = ring.Along(k, normal[n]);
      const Arc face = Above(cos_eps, cos_eps_pr);
      if (face.kind == Arc::kNone) continue;
      Cuts cuts = shared;
      cuts.Insert(face);
      std::array<double, C> sum{};
      for (int c = 0; c + 1 < cuts.size(); ++c) {
        const Azimuth& lo = cuts[c];
        const Azimuth& hi = cuts[c + 1];
        if (!(hi.phi > lo.phi)) continue;
        // Lit, seen by the face and in front of the sensor throughout, or not at all.
        const double phi_mid = 0.5 * (lo.phi + hi.phi);
        if (!lit.lit.Contains(phi_mid) || !face.Contains(phi_mid) || !in_view.Contains(phi_mid)) {
          continue;
        }
        if (unshaded.Contains(phi_mid)) {  // K = 1 on the whole arc
          for (int j = 0; j < C; ++j) {
            sum[j] += ProductAntiderivative(lit.h[j], cos_eps, hi) -
                      ProductAntiderivative(lit.h[j], cos_eps, lo);
          }
          continue;
        }
        // Where the baffle shades the cell, a Gauss rule in v = tan(δ/2), δ = φ − the arc's
        // middle, on the whole arc or, when it is longer than π, on each half: |v| ≤ 1, and
        // (cos δ, sin δ) = (1 − v², 2v) / D with D = 1 + v². A harmonic there is h' / D, h'
        // the harmonic of the unnormalised (1 − v², 2v) with a0 D for a0; dφ = 2 dv / D; and
        // the shading law K of cos α = X' / D (sensor::PyramidSensor::IlluminationFromCosAlpha,
        // (1 + tan β tan α_M) / (1 + tan β tan α)) is (1 + tan β tan α_M) X' /
        // (X' + tan β √(D² − X'²)). So each point costs one square root and one division.
        const Azimuth mid = Middle(lo, hi);
        const Azimuth ends[3] = {lo, mid, hi};
        const bool split = hi.phi - lo.phi > kPi;
        for (int part = 0; part < (split ? 2 : 1); ++part) {
          const Azimuth& a = ends[split ? part : 0];
          const Azimuth& b = ends[split ? part + 1 : 2];
          const Azimuth m = Middle(a, b);
          // tan(Δ/4) for the half's length Δ ≤ π: |e_b − e_a| / (2 + |e_a + e_b|).
          const double dc = b.c - a.c, ds = b.s - a.s, pc = a.c + b.c, ps = a.s + b.s;
          const double t = std::sqrt(dc * dc + ds * ds) / (2.0 + std::sqrt(pc * pc + ps * ps));
          // All the rule's points at once, as arrays, so that the work vectorises.
          const Points v = t * arc_nodes, v2 = v.square(), d = 1.0 + v2;
          const Points cd = 1.0 - v2, sd = 2.0 * v;
          const Points cp = m.c * cd - m.s * sd, sp = m.s * cd + m.c * sd;
          auto at = [&](const Harmonic& h) { return Points(h.a0 * d + h.a1 * cp + h.a2 * sp); };
          const Points x = at(cos_alpha);
          const Points root = ((d - x) * (d + x)).max(0.0).sqrt();
          const Points numerator =
              (x >= cos_alpha_m * d).select(1.0, (x > 0.0).select(k_numerator * x, 0.0));
          const Points denominator = (x >= cos_alpha_m * d).select(1.0, x + tan_beta * root);
          // 2 dv / D, K, cos ε_n / D, the light / D: 2 K cos ε_n' light' / D³.
          const Points common =
              2.0 * arc_weights * numerator * at(cos_eps) / (denominator * d * d * d);
          for (int j = 0; j < C; ++j) {
            const double arc = C == 1 ? (common * at(lit.h[j]).max(0.0)).sum()
                                      : (common * at(lit.h[j])).sum();
            sum[j] += arc * t;
          }
        }
      }
      for (int j = 0; j < C; ++j) sums[n][j] += sum[j] * weight;
    }
  });
  return sums;
}

}  // namespace

double AlbedoOf(const AlbedoParams& params, Body body) {
  switch (body) {
    case Body::kMoon: return params.moon;
    case Body::kEarth: return params.earth;
    case Body::kNone: break;
  }
  return 0.0;
}

AlbedoView MakeAlbedoView(const Eigen::Vector3d& body_S, const Eigen::Vector3d& sun_S,
                          double body_radius_km, double distance_km) {
  if (!std::isfinite(body_radius_km) || !(body_radius_km > 0.0)) {
    throw ParameterError("body radius [km]", fmt::format("{}", body_radius_km),
                         "a finite number above 0");
  }
  if (!std::isfinite(distance_km) || !(distance_km > body_radius_km)) {
    throw ParameterError("distance to the body's centre [km]", fmt::format("{}", distance_km),
                         fmt::format("a finite number above the body's radius, {} km (the "
                                     "spacecraft outside the body)",
                                     body_radius_km));
  }
  auto unit = [](const Eigen::Vector3d& v, const char* what) {
    if (auto u = TryNormalize(v)) return *u;
    throw std::invalid_argument(fmt::format("{} ({}, {}, {}) {}", what, v.x(), v.y(), v.z(),
                                            v.allFinite() ? "is zero; give a non-zero vector"
                                                          : "has a non-finite component"));
  };
  return {.body_S = unit(body_S, "the body's direction"),
          .sun_S = unit(sun_S, "the Sun's direction"),
          .sin_angular_radius = body_radius_km / distance_km};
}

sensor::Currents PointBodyCurrents(const sensor::PyramidSensor& sensor, const AlbedoView& view,
                                   double albedo) {
  if (NothingLitInView(view)) return {0.0, 0.0, 0.0, 0.0};  // not the phase law's trace near g = π
  const double cos_g = std::clamp(-view.sun_S.dot(view.body_S), -1.0, 1.0), g = std::acos(cos_g);
  const double k = view.sin_angular_radius;
  const double flux = 2.0 / 3.0 * albedo * k * k * (std::sin(g) + (kPi - g) * cos_g) / kPi;
  sensor::Currents currents = sensor::MeasureCurrents(sensor, view.body_S);
  for (double& current : currents) current *= flux;
  return currents;
}

sensor::Currents ReflectedCurrents(const sensor::PyramidSensor& sensor, const AlbedoView& view,
                                   double albedo, const AlbedoQuadrature& quadrature) {
  // Checked first, whatever the geometry (IntegrateDisc checks it again).
  GaussRule(quadrature.ring_points, "ring_points"), GaussRule(quadrature.arc_points, "arc_points");
  if (albedo * view.sin_angular_radius * view.sin_angular_radius <= kPointBodyMax &&
      quadrature.ring_points == AlbedoQuadrature{}.ring_points &&
      quadrature.arc_points == AlbedoQuadrature{}.arc_points) {
    return PointBodyCurrents(sensor, view, albedo);  // 0 where NothingLitInView
  }
  if (NothingLitInView(view)) return {0.0, 0.0, 0.0, 0.0};
  sensor::Currents currents{0.0, 0.0, 0.0, 0.0};
  const Eigen::Vector3d u = -view.body_S;
  // (The Sun more than 90° + γ_m from the zenith, lighting no visible point, is NothingLitInView.)
  const double sun_zenith = AngleBetween(view.sun_S, u);
  const FaceSums<1> sums = IntegrateDisc<1>(
      sensor, view.body_S, view.sin_angular_radius, quadrature,
      [&](auto&& axis_of) {
        return [sun = axis_of(view.sun_S)](const Ring& ring) {
          const Harmonic cos_i = ring.Normal(sun);
          return RingLight<1>{{cos_i}, cos_i, Above(cos_i, 0.0)};
        };
      },
      [&](const Rings& rings, auto&& add) { AddTerminatorBreaks(rings, sun_zenith, add); });
  const double scale = sensor.params().i_max * albedo / kPi;
  for (int n = 0; n < 4; ++n) currents[n] = std::max(0.0, sums[n][0] * scale);
  return currents;
}

namespace {

// The moments over the part of the visible disc that `sun_S` lights, or (null) over all of it.
std::array<Eigen::Vector3d, 4> Moments(const sensor::PyramidSensor& sensor,
                                       const Eigen::Vector3d& body_S, double sin_angular_radius,
                                       const Eigen::Vector3d* sun_S,
                                       const AlbedoQuadrature& quadrature) {
  const double sun_zenith = sun_S ? AngleBetween(*sun_S, -body_S) : 0.0;
  const FaceSums<3> sums = IntegrateDisc<3>(
      sensor, body_S, sin_angular_radius, quadrature,
      [&](auto&& axis_of) {
        // The surface normal's components along S's axes, and along the Sun.
        const std::array<Axis, 3> axes{axis_of(Eigen::Vector3d::UnitX()),
                                       axis_of(Eigen::Vector3d::UnitY()),
                                       axis_of(Eigen::Vector3d::UnitZ())};
        const Axis sun = axis_of(sun_S ? *sun_S : -body_S);
        const bool whole = sun_S == nullptr;
        return [axes, sun, whole](const Ring& ring) {
          RingLight<3> light{{}, ring.Normal(sun), {Arc::kAll}};
          if (!whole) light.lit = Above(light.cos_i, 0.0);
          for (int j = 0; j < 3; ++j) light.h[j] = ring.Normal(axes[j]);
          return light;
        };
      },
      [&](const Rings& rings, auto&& add) {
        if (sun_S) AddTerminatorBreaks(rings, sun_zenith, add);
      });
  std::array<Eigen::Vector3d, 4> moments;
  for (int n = 0; n < 4; ++n) moments[n] = Eigen::Vector3d(sums[n][0], sums[n][1], sums[n][2]);
  return moments;
}

}  // namespace

std::array<Eigen::Vector3d, 4> FullyLitMoments(const sensor::PyramidSensor& sensor,
                                               const Eigen::Vector3d& body_S,
                                               double sin_angular_radius,
                                               const AlbedoQuadrature& quadrature) {
  return Moments(sensor, body_S, sin_angular_radius, nullptr, quadrature);
}

std::array<Eigen::Vector3d, 4> LitMoments(const sensor::PyramidSensor& sensor,
                                          const Eigen::Vector3d& body_S,
                                          double sin_angular_radius, const Eigen::Vector3d& sun_S,
                                          const AlbedoQuadrature& quadrature) {
  return Moments(sensor, body_S, sin_angular_radius, &sun_S, quadrature);
}

bool FullyLit(const AlbedoView& view) {
  const double k = view.sin_angular_radius;
  return -view.sun_S.dot(view.body_S) >= std::sqrt((1.0 - k) * (1.0 + k));
}

namespace {
constexpr int kPolarSteps = 180;  // 1° from the boresight to its opposite
constexpr int kAzimuths = 360;    // 1° around it
constexpr double kStepRad = kPi / kPolarSteps;
constexpr int kValues = 12;       // three moments for each of four faces
const double kCosBoresightSunMax = std::cos(kBoresightSunMaxRad);
using NodeValues = std::array<double, kValues>;
}  // namespace

struct ReflectedLightTable::Nodes {
  static constexpr std::uint8_t kEmpty = 0, kBusy = 1, kReady = 2;
  static constexpr std::size_t kCount = (kPolarSteps + 1) * kAzimuths;
  // The values are left unwritten until a node is filled, so that a table costs memory only
  // for the nodes it fills.
  Nodes() : state(kCount), values(new NodeValues[kCount]) {
    for (auto& s : state) s.store(kEmpty, std::memory_order_relaxed);
  }
  std::vector<std::atomic<std::uint8_t>> state;
  std::unique_ptr<NodeValues[]> values;
  std::atomic<long> integrated{0};
};

ReflectedLightTable::ReflectedLightTable(const sensor::PyramidSensor& sensor,
                                         double sin_angular_radius)
    : sensor_(sensor),
      k_(sin_angular_radius),
      nodes_{std::make_unique<Nodes>(), std::make_unique<Nodes>()} {
  if (!(k_ > 0.0 && k_ < 1.0)) {
    throw ParameterError("R / d of the reflected-light table", fmt::format("{}", k_),
                         "a number in (0, 1): the spacecraft outside the body");
  }
}
ReflectedLightTable::~ReflectedLightTable() = default;

long ReflectedLightTable::nodes_integrated() const {
  return nodes_[0]->integrated.load(std::memory_order_relaxed) +
         nodes_[1]->integrated.load(std::memory_order_relaxed);
}

namespace {
// Node (i, j) of the grid: i·1° from +X, j·1° in azimuth from +Y towards +Z; i outside
// [0, 180] reflects through the pole (i → −i or 360 − i, half a turn in azimuth). Both poles
// are one node each.
std::pair<int, int> Wrapped(int i, int j) {
  if (i < 0) i = -i, j += kAzimuths / 2;
  if (i > kPolarSteps) i = 2 * kPolarSteps - i, j += kAzimuths / 2;
  j %= kAzimuths;
  if (j < 0) j += kAzimuths;
  if (i == 0 || i == kPolarSteps) j = 0;
  return {i, j};
}

// Catmull–Rom weights for the nodes at −1, 0, 1, 2 around t in [0, 1).
std::array<double, 4> CatmullRom(double t) {
  const double t2 = t * t, t3 = t2 * t;
  return {0.5 * (-t + 2.0 * t2 - t3), 0.5 * (2.0 - 5.0 * t2 + 3.0 * t3),
          0.5 * (t + 4.0 * t2 - 3.0 * t3), 0.5 * (t3 - t2)};
}
}  // namespace

std::array<Eigen::Vector3d, 4> ReflectedLightTable::Moments(const Eigen::Vector3d& body_S,
                                                            bool boresight_sun) const {
  const double fi = OffBoresightAngle(body_S) / kStepRad,
               fj = heliotrope::Azimuth(body_S) / kStepRad;
  const int i0 = std::min(static_cast<int>(fi), kPolarSteps - 1);
  const int j0 = std::min(static_cast<int>(fj), kAzimuths - 1);
  const std::array<double, 4> wi = CatmullRom(fi - i0), wj = CatmullRom(fj - j0);
  NodeValues sum{};
  for (int di = 0; di < 4; ++di) {
    for (int dj = 0; dj < 4; ++dj) {
      const auto [i, j] = Wrapped(i0 - 1 + di, j0 - 1 + dj);
      const NodeValues v = NodeAt(boresight_sun ? 1 : 0, i, j);
      const double w = wi[di] * wj[dj];
      for (int q = 0; q < kValues; ++q) sum[q] += w * v[q];
    }
  }
  std::array<Eigen::Vector3d, 4> moments;
  for (int n = 0; n < 4; ++n) moments[n] = Eigen::Vector3d(sum[3 * n], sum[3 * n + 1], sum[3 * n + 2]);
  return moments;
}

namespace {

// The pyramid's symmetry: turning S about the boresight by a quarter turn, or mirroring it in
// the plane between two neighbouring faces, takes the faces onto one another. So the node at
// azimuth j is the image under one such g of a node at 0..45°: the disc there is g's image, and
// its moments are those of the face g takes onto this one, turned by g.
struct NodeSymmetry {
  int canonical_j = 0;
  Eigen::Matrix3d g = Eigen::Matrix3d::Identity();  // node direction = g · canonical direction
};

NodeSymmetry SymmetryOf(int j) {
  constexpr int kQuarter = kAzimuths / 4, kEighth = kAzimuths / 8;
  NodeSymmetry symmetry;
  // j = 90° q + within: `within` turned by q quarters, or, past 45°, the mirror image of
  // 90° − within (Y and Z exchanged) turned so.
  int within = j % kQuarter;
  if (within > kEighth) {
    within = kQuarter - within;
    symmetry.g << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0;
  }
  symmetry.canonical_j = within;
  Eigen::Matrix3d quarter;  // +90° in azimuth, from +Y towards +Z
  quarter << 1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0;
  // j = within, or the mirror image of within, turned by whole quarters: j - (j mod 90°).
  for (int q = 0; q < j / kQuarter; ++q) symmetry.g = quarter * symmetry.g;
  return symmetry;
}

}  // namespace

std::array<double, 12> ReflectedLightTable::NodeAt(int grid, int i, int j) const {
  Nodes& nodes = *nodes_[grid];
  const std::size_t index = static_cast<std::size_t>(i) * kAzimuths + static_cast<std::size_t>(j);
  std::atomic<std::uint8_t>& state = nodes.state[index];
  if (state.load(std::memory_order_acquire) == Nodes::kReady) return nodes.values[index];
  NodeValues values;
  const NodeSymmetry symmetry = SymmetryOf(j);
  const bool integrate = symmetry.canonical_j == j;
  if (integrate) {
    const Eigen::Vector3d body_S = SunFromAngles(i * kStepRad, j * kStepRad);
    const std::array<Eigen::Vector3d, 4> moments =
        grid == 0 ? FullyLitMoments(sensor_, body_S, k_)
                  : LitMoments(sensor_, body_S, k_, Eigen::Vector3d::UnitX());
    for (int n = 0; n < 4; ++n) {
      for (int c = 0; c < 3; ++c) values[3 * n + c] = moments[n][c];
    }
  } else {
    const NodeValues canonical = NodeAt(grid, i, symmetry.canonical_j);
    const std::array<Eigen::Vector3d, 4>& normals = sensor_.normals();
    for (int n = 0; n < 4; ++n) {
      // The face whose normal g takes onto this face's.
      const Eigen::Vector3d source_normal = symmetry.g.transpose() * normals[n];
      int source = 0;
      for (int m = 1; m < 4; ++m) {
        if (normals[m].dot(source_normal) > normals[source].dot(source_normal)) source = m;
      }
      const Eigen::Vector3d moment = symmetry.g * Eigen::Vector3d(canonical[3 * source],
                                                                  canonical[3 * source + 1],
                                                                  canonical[3 * source + 2]);
      for (int c = 0; c < 3; ++c) values[3 * n + c] = moment[c];
    }
  }
  std::uint8_t expected = Nodes::kEmpty;
  if (state.compare_exchange_strong(expected, Nodes::kBusy, std::memory_order_acq_rel)) {
    nodes.values[index] = values;
    state.store(Nodes::kReady, std::memory_order_release);
    if (integrate) nodes.integrated.fetch_add(1, std::memory_order_relaxed);
  }
  return values;
}

sensor::Currents ReflectedLightTable::CurrentsFrom(const AlbedoView& view, double albedo,
                                                   bool boresight_sun) const {
  const std::array<Eigen::Vector3d, 4> moments = Moments(view.body_S, boresight_sun);
  const double scale = sensor_.params().i_max * albedo / kPi;
  sensor::Currents currents;
  for (int n = 0; n < 4; ++n) currents[n] = std::max(0.0, scale * view.sun_S.dot(moments[n]));
  return currents;
}

sensor::Currents ReflectedLightTable::FullyLitCurrents(const AlbedoView& view,
                                                       double albedo) const {
  return CurrentsFrom(view, albedo, false);
}

sensor::Currents ReflectedLightTable::BoresightSunCurrents(const AlbedoView& view,
                                                           double albedo) const {
  return CurrentsFrom(view, albedo, true);
}

std::optional<sensor::Currents> ReflectedLightTable::Currents(const AlbedoView& view,
                                                              double albedo) const {
  if (FullyLit(view)) return FullyLitCurrents(view, albedo);
  if (k_ <= kBoresightSunMaxSinRadius && view.sun_S.x() >= kCosBoresightSunMax) {
    return BoresightSunCurrents(view, albedo);
  }
  return std::nullopt;
}

std::shared_ptr<const ReflectedLightTable> SharedReflectedLightTable(
    const sensor::PyramidSensor& sensor, double sin_angular_radius) {
  // The last few tables asked for, most recent first: a campaign's cases, built one after
  // another, find theirs; a sweep over altitudes does not keep every one.
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const ReflectedLightTable>> tables;
  constexpr std::size_t kKept = 4;
  const std::lock_guard<std::mutex> lock(mutex);
  const sensor::PyramidSensorParams& p = sensor.params();
  for (auto it = tables.begin(); it != tables.end(); ++it) {
    const sensor::PyramidSensorParams& q = (*it)->sensor().params();
    if ((*it)->sin_angular_radius() == sin_angular_radius && q.beta == p.beta &&
        q.alpha_m == p.alpha_m && q.eps_pr == p.eps_pr && q.i_max == p.i_max) {
      std::rotate(tables.begin(), it, it + 1);
      return tables.front();
    }
  }
  tables.insert(tables.begin(), std::make_shared<const ReflectedLightTable>(sensor, sin_angular_radius));
  if (tables.size() > kKept) tables.pop_back();
  return tables.front();
}

namespace {

// The frame of a view: the body's direction, the Sun's direction across it, their cross
// product (columns). False where the Sun is along the body's direction.
bool ViewFrame(const AlbedoView& view, Eigen::Matrix3d* frame) {
  const Eigen::Vector3d across = view.sun_S - view.sun_S.dot(view.body_S) * view.body_S;
  const double norm = across.norm();
  if (!(norm > 1e-6)) return false;
  frame->col(0) = view.body_S;
  frame->col(1) = across / norm;
  frame->col(2) = view.body_S.cross(frame->col(1));
  return true;
}

}  // namespace

ReflectedLightCache::ReflectedLightCache(double update_rad,
                                         std::shared_ptr<const ReflectedLightTable> table)
    : cos_update_(std::cos(update_rad)),
      update_rad_(update_rad),
      // The rotation F F_lastᵀ turns by θ where its trace is 1 + 2 cos θ.
      min_common_trace_(1.0 + 2.0 * std::cos(kCommonTurnAllowance * update_rad)),
      table_(std::move(table)) {}

bool ReflectedLightCache::Reusable(const AlbedoView& view) const {
  if (integrations_ + lookups_ == 0) return false;
  if (!(view.sin_angular_radius >= min_sin_radius_ && view.sin_angular_radius <= max_sin_radius_)) {
    return false;
  }
  if (view.body_S.dot(last_.body_S) >= cos_update_ && view.sun_S.dot(last_.sun_S) >= cos_update_) {
    return true;
  }
  // The angle between the body and the Sun within update of its own: its cosine within the
  // cosines of the ends (cos falls over [0, π]).
  const double cos_apart = view.body_S.dot(view.sun_S);
  Eigen::Matrix3d frame;
  return last_frame_ok_ && cos_apart >= min_cos_apart_ && cos_apart <= max_cos_apart_ &&
         ViewFrame(view, &frame) && frame.cwiseProduct(last_frame_).sum() >= min_common_trace_;
}

sensor::Currents ReflectedLightCache::At(const sensor::PyramidSensor& sensor,
                                         const AlbedoView& view, double albedo,
                                         const AlbedoQuadrature& quadrature) {
  ++calls_;
  if (NothingLitInView(view)) {
    ++unlit_;
    return {0.0, 0.0, 0.0, 0.0};
  }
  if (Reusable(view)) return currents_;
  std::optional<sensor::Currents> looked_up;
  if (table_ && albedo <= kTableAlbedoMax &&
      std::abs(view.sin_angular_radius - table_->sin_angular_radius()) <=
          1e-9 * table_->sin_angular_radius()) {
    looked_up = table_->Currents(view, albedo);
  }
  if (looked_up) {
    currents_ = *looked_up;
    ++lookups_;
  } else {
    currents_ = ReflectedCurrents(sensor, view, albedo, quadrature);
    ++integrations_;
  }
  last_ = view;
  // The bounds of the reuse rule for this view (Reusable).
  const double radius = std::asin(view.sin_angular_radius);
  min_sin_radius_ = std::min(view.sin_angular_radius, std::sin(std::max(0.0, radius - update_rad_)));
  max_sin_radius_ = std::max(view.sin_angular_radius, std::sin(std::min(kHalfPi, radius + update_rad_)));
  const double apart = AngleBetween(view.body_S, view.sun_S);
  min_cos_apart_ = std::cos(std::min(kPi, apart + update_rad_));
  max_cos_apart_ = std::cos(std::max(0.0, apart - update_rad_));
  last_frame_ok_ = ViewFrame(view, &last_frame_);
  return currents_;
}

bool NothingLitInView(const AlbedoView& view) {
  const double k = view.sin_angular_radius;
  // The Sun within the disc's angular radius asin k of its centre: every point the spacecraft
  // sees is beyond the terminator (the Sun 90° + γ_m or more from the zenith, cos γ_m = k).
  // The disc's near edge 90° or more from the boresight: all of it behind the sensor.
  return view.sun_S.dot(view.body_S) >= std::sqrt((1.0 - k) * (1.0 + k)) || view.body_S.x() <= -k;
}

double LitVisibleFraction(const AlbedoView& view) {
  const Rings rings(view.sin_angular_radius);
  const double sun_zenith = AngleBetween(view.sun_S, -view.body_S);
  if (sun_zenith >= kPi - rings.theta_m) return 0.0;  // 90° + γ_m: the whole disc is dark
  std::array<double, 4> breaks{0.0, rings.theta_m, 0.0, 0.0};
  int count = 2;
  AddTerminatorBreaks(rings, sun_zenith, [&](double theta) {
    if (theta > 0.0 && theta < rings.theta_m) breaks[count++] = theta;
  });
  std::sort(breaks.begin(), breaks.begin() + count);
  const double cos_zenith = std::cos(sun_zenith), sin_zenith = std::sin(sun_zenith);
  double lit = 0.0;
  ForEachRing(breaks.data(), count, RuleOf<32>(), [&](double theta, double d_theta) {
    const Ring ring(rings, theta);
    // The ring's lit arc: cos γ cos ψ + sin γ sin ψ cos φ > 0.
    const Arc arc = Above({ring.x * cos_zenith, ring.y * sin_zenith, 0.0, 0.0}, 0.0);
    const double length = arc.kind == Arc::kAll ? kTwoPi : arc.kind == Arc::kNone ? 0.0 : arc.hi.phi - arc.lo.phi;
    lit += length * ring.sin_theta * d_theta;
  });
  // The disc's solid angle 2π (1 − cos θ_m), with 1 − cos θ_m = k² / (1 + cos θ_m).
  const double k = rings.k;
  const double disc = kTwoPi * k * k / (1.0 + std::sqrt((1.0 - k) * (1.0 + k)));
  return std::clamp(lit / disc, 0.0, 1.0);
}

}  // namespace heliotrope::environment

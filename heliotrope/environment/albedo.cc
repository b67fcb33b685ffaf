#include "heliotrope/environment/albedo.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/quadrature.h"

namespace heliotrope::environment {
namespace {

// a0 + a1 cos φ + a2 sin φ: how cos i, cos ε_n and cos α vary around one ring.
struct Harmonic {
  double a0, a1, a2;
  double At(double cos_phi, double sin_phi) const { return a0 + a1 * cos_phi + a2 * sin_phi; }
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
};

Arc Above(const Harmonic& h, double level) {
  const double amplitude = std::sqrt(h.a1 * h.a1 + h.a2 * h.a2);
  if (!(amplitude > 0.0)) return {h.a0 > level ? Arc::kAll : Arc::kNone};
  const double q = (level - h.a0) / amplitude;
  if (q <= -1.0) return {Arc::kAll};
  if (q >= 1.0) return {Arc::kNone};
  const double centre = std::atan2(h.a2, h.a1), half = std::acos(q);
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

struct Rule {
  const double* nodes;
  const double* weights;
  int size;
};

template <int N>
Rule RuleOf() {
  const auto& rule = GaussLegendre<N>::Get();
  return {rule.nodes.data(), rule.weights.data(), N};
}

Rule RingRule(int points) {
  switch (points) {
    case 8: return RuleOf<8>();
    case 16: return RuleOf<16>();
    case 32: return RuleOf<32>();
  }
  throw std::invalid_argument(
      fmt::format("AlbedoQuadrature::ring_points = {}: use 8, 16 or 32", points));
}

Rule ArcRule(int points) {
  switch (points) {
    case 6: return RuleOf<6>();
    case 12: return RuleOf<12>();
    case 16: return RuleOf<16>();
  }
  throw std::invalid_argument(
      fmt::format("AlbedoQuadrature::arc_points = {}: use 6, 12 or 16", points));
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

  // The ring at the central angle γ is seen at tan θ = k sin γ / (1 − k cos γ).
  double ThetaOfGamma(double gamma) const {
    return std::atan2(k * std::sin(gamma), 1.0 - k * std::cos(gamma));
  }
};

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
      const double tau = kHalfPi * (rule.nodes[i] + 1.0);
      const double theta = lo + 0.5 * span * (1.0 - std::cos(tau));
      f(theta, 0.5 * span * std::sin(tau) * kHalfPi * rule.weights[i]);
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
  Harmonic Along(double k, const Eigen::Vector3d& a_ue) const {
    return {(k * x - 1.0) * a_ue.x() / r, k * y * a_ue.y() / r, k * y * a_ue.z() / r};
  }
};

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
  return {.body_S = sensor::NormalizeSunVector(body_S),
          .sun_S = sensor::NormalizeSunVector(sun_S),
          .sin_angular_radius = body_radius_km / distance_km};
}

sensor::Currents ReflectedCurrents(const sensor::PyramidSensor& sensor, const AlbedoView& view,
                                   double albedo, const AlbedoQuadrature& quadrature) {
  const Rule ring_rule = RingRule(quadrature.ring_points);
  const Rule arc_rule = ArcRule(quadrature.arc_points);
  sensor::Currents currents{0.0, 0.0, 0.0, 0.0};
  const Rings rings(view.sin_angular_radius);
  const Eigen::Vector3d& nadir = view.body_S;
  const Eigen::Vector3d u = -nadir;  // zenith at the sub-spacecraft point
  const Eigen::Vector3d boresight = Eigen::Vector3d::UnitX();
  // Nothing lit in view: the Sun more than 90° + γ_m from the zenith lights no visible point;
  // the disc beyond 90° + θ_m from the boresight is behind the sensor.
  const double sun_zenith = AngleBetween(view.sun_S, u), gamma_m = kHalfPi - rings.theta_m;
  if (sun_zenith >= kHalfPi + gamma_m) return currents;
  if (AngleBetween(boresight, nadir) >= kHalfPi + rings.theta_m) return currents;
  const double eps_pr = sensor.params().eps_pr, alpha_m = sensor.params().alpha_m;
  const double cos_eps_pr = sensor.cos_eps_pr(), cos_alpha_m = std::cos(alpha_m);
  // The baffle's K (eq. 4) for 0 < X < cos α_M, as sensor.IlluminationFromCosAlpha has it,
  // inline: it is the innermost loop's.
  const double tan_beta = std::tan(sensor.params().beta);
  const double k_numerator = 1.0 + tan_beta * std::tan(alpha_m);
  auto shading = [&](double x) {
    if (!(x > 0.0)) return 0.0;
    return k_numerator * x / (x + tan_beta * std::sqrt((1.0 - x) * (1.0 + x)));
  };

  std::array<bool, 4> sees{};
  std::array<double, 32> breaks{};
  int count = 0;
  auto add = [&](double theta) {
    if (theta > 0.0 && theta < rings.theta_m) breaks[count++] = theta;
  };
  breaks[count++] = 0.0;
  breaks[count++] = rings.theta_m;
  // The terminator: the rings at γ < 90° − ψ are wholly lit, those at γ < ψ − 90° wholly dark.
  for (double gamma : {kHalfPi - sun_zenith, sun_zenith - kHalfPi}) {
    if (gamma > 0.0) add(rings.ThetaOfGamma(gamma));
  }
  AddConeBreaks(boresight, nadir, kHalfPi, add);
  AddConeBreaks(boresight, nadir, alpha_m, add);
  bool any = false;
  for (int n = 0; n < 4; ++n) {
    sees[n] = AngleBetween(sensor.normals()[n], nadir) < eps_pr + rings.theta_m;
    if (sees[n]) AddConeBreaks(sensor.normals()[n], nadir, eps_pr, add), any = true;
  }
  if (!any) return currents;
  std::sort(breaks.begin(), breaks.begin() + count);

  // Components along (u, e1, e2), the ring's frame: n_P = cos γ u + sin γ (cos φ e1 + sin φ e2).
  const Eigen::Vector3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  auto in_ring_frame = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(v.dot(u), v.dot(e1), v.dot(e2));
  };
  const Eigen::Vector3d sun = in_ring_frame(view.sun_S), x_axis = in_ring_frame(boresight);
  std::array<Eigen::Vector3d, 4> normal;
  for (int n = 0; n < 4; ++n) normal[n] = in_ring_frame(sensor.normals()[n]);
  const double k = rings.k;

  ForEachRing(breaks.data(), count, ring_rule, [&](double theta, double d_theta) {
    const Ring ring(rings, theta);
    const Harmonic cos_i{ring.x * sun.x(), ring.y * sun.y(), ring.y * sun.z()};
    const Arc lit = Above(cos_i, 0.0);
    if (lit.kind == Arc::kNone) return;
    const Harmonic cos_alpha = ring.Along(k, x_axis);
    const Arc in_view = Above(cos_alpha, 0.0);
    if (in_view.kind == Arc::kNone) return;
    const Arc unshaded = Above(cos_alpha, cos_alpha_m);
    const double weight = ring.sin_theta * d_theta;
    for (int n = 0; n < 4; ++n) {
      if (!sees[n]) continue;
      const Harmonic cos_eps = ring.Along(k, normal[n]);
      const Arc face = Above(cos_eps, cos_eps_pr);
      if (face.kind == Arc::kNone) continue;
      Cuts cuts;
      cuts.Add(lit), cuts.Add(in_view), cuts.Add(unshaded), cuts.Add(face);
      cuts.Sort();
      double sum = 0.0;
      for (int c = 0; c + 1 < cuts.size(); ++c) {
        const Azimuth& lo = cuts[c];
        const Azimuth& hi = cuts[c + 1];
        if (!(hi.phi > lo.phi)) continue;
        const Azimuth mid = Middle(lo, hi);
        if (!(cos_i.At(mid.c, mid.s) > 0.0) || !(cos_eps.At(mid.c, mid.s) > cos_eps_pr)) continue;
        const double x_mid = cos_alpha.At(mid.c, mid.s);
        if (!(x_mid > 0.0)) continue;
        if (x_mid >= cos_alpha_m) {  // K = 1 on the whole arc
          sum += ProductAntiderivative(cos_i, cos_eps, hi) - ProductAntiderivative(cos_i, cos_eps, lo);
          continue;
        }
        // Where the baffle shades the cell, a Gauss rule in v = tan(δ/2), δ = φ − the arc's
        // middle, on the whole arc or, when it is longer than π, on each half: cos δ and
        // sin δ are then rational in v, and |v| ≤ 1.
        const Azimuth ends[3] = {lo, mid, hi};
        const bool split = hi.phi - lo.phi > kPi;
        for (int part = 0; part < (split ? 2 : 1); ++part) {
          const Azimuth& a = ends[split ? part : 0];
          const Azimuth& b = ends[split ? part + 1 : 2];
          const Azimuth m = Middle(a, b);
          // tan(Δ/4) for the half's length Δ ≤ π: |e_b − e_a| / (2 + |e_a + e_b|).
          const double dc = b.c - a.c, ds = b.s - a.s, pc = a.c + b.c, ps = a.s + b.s;
          const double t = std::sqrt(dc * dc + ds * ds) / (2.0 + std::sqrt(pc * pc + ps * ps));
          double arc = 0.0;
          for (int j = 0; j < arc_rule.size; ++j) {
            const double v = t * arc_rule.nodes[j], w = 1.0 / (1.0 + v * v);
            const double cd = (1.0 - v * v) * w, sd = 2.0 * v * w;
            const double cp = m.c * cd - m.s * sd, sp = m.s * cd + m.c * sd;
            arc += arc_rule.weights[j] * 2.0 * w * std::max(0.0, cos_i.At(cp, sp)) *
                   shading(cos_alpha.At(cp, sp)) * cos_eps.At(cp, sp);
          }
          sum += arc * t;
        }
      }
      currents[n] += sum * weight;
    }
  });
  const double scale = sensor.params().i_max * albedo / kPi;
  for (double& current : currents) current = std::max(0.0, current * scale);
  return currents;
}

double LitVisibleFraction(const AlbedoView& view) {
  const Rings rings(view.sin_angular_radius);
  const double sun_zenith = AngleBetween(view.sun_S, -view.body_S);
  if (sun_zenith >= kPi - rings.theta_m) return 0.0;  // 90° + γ_m: the whole disc is dark
  std::array<double, 4> breaks{0.0, rings.theta_m, 0.0, 0.0};
  int count = 2;
  for (double gamma : {kHalfPi - sun_zenith, sun_zenith - kHalfPi}) {
    const double theta = gamma > 0.0 ? rings.ThetaOfGamma(gamma) : 0.0;
    if (theta > 0.0 && theta < rings.theta_m) breaks[count++] = theta;
  }
  std::sort(breaks.begin(), breaks.begin() + count);
  const double cos_zenith = std::cos(sun_zenith), sin_zenith = std::sin(sun_zenith);
  double lit = 0.0;
  ForEachRing(breaks.data(), count, RuleOf<32>(), [&](double theta, double d_theta) {
    const Ring ring(rings, theta);
    // The ring's lit arc: cos γ cos ψ + sin γ sin ψ cos φ > 0.
    const Arc arc = Above({ring.x * cos_zenith, ring.y * sin_zenith, 0.0}, 0.0);
    const double length = arc.kind == Arc::kAll ? kTwoPi : arc.kind == Arc::kNone ? 0.0 : arc.hi.phi - arc.lo.phi;
    lit += length * ring.sin_theta * d_theta;
  });
  // The disc's solid angle 2π (1 − cos θ_m), with 1 − cos θ_m = k² / (1 + cos θ_m).
  const double k = rings.k;
  const double disc = kTwoPi * k * k / (1.0 + std::sqrt((1.0 - k) * (1.0 + k)));
  return std::clamp(lit / disc, 0.0, 1.0);
}

}  // namespace heliotrope::environment

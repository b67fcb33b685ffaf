// The model-inverting estimator from three cells: one face excluded, its current unknown
// (model_estimator.h; docs/estimators.md, "Three cells and a faulty cell").

#include <algorithm>
#include <cmath>

#include "heliotrope/estimation/model_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/roots.h"

namespace heliotrope::estimation {
namespace {

constexpr int kArcSamples = 32;  // of ψ around the lit face's normal
constexpr int kRhoSamples = 16;  // of ρ, the angle from the normal, for the first crossing
constexpr int kBisections = 48;  // of ψ, and of X for opposite faces; stops at a bracket of 1e-13

// The point of [lo, hi] where `inside` turns from true (at lo) to false (at hi): bisection.
template <typename F>
double BisectEdge(F&& inside, double lo, double hi) {
  for (int k = 0; k < kBisections && std::abs(hi - lo) > 1e-13; ++k) {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

double LargestPairAngle(const SunEstimate& e) {
  double spread = 0.0;
  for (int i = 0; i < e.n_candidates; ++i) {
    for (int j = i + 1; j < e.n_candidates; ++j) {
      spread = std::max(spread, AngleBetween(e.candidates[static_cast<std::size_t>(i)],
                                             e.candidates[static_cast<std::size_t>(j)]));
    }
  }
  return spread;
}

// The candidate nearest the boresight as the pick; the spread; unique when they coincide.
void PickNearestBoresightOf(SunEstimate* e) {
  int pick = 0;
  for (int i = 1; i < e->n_candidates; ++i) {
    if (e->candidates[static_cast<std::size_t>(i)].x() >
        e->candidates[static_cast<std::size_t>(pick)].x())
      pick = i;
  }
  e->sun_S = e->candidates[static_cast<std::size_t>(pick)];
  e->spread_rad = LargestPairAngle(*e);
  e->unique = e->n_candidates == 1 || e->spread_rad < 1e-9;
}

bool Opposite(int a, int b) { return (a ^ b) == 1; }  // faces 0, 1 (±Z) and 2, 3 (±Y)

// The face that is none of a, b, x (three different faces).
int ThirdFace(int a, int b, int x) { return 6 - a - b - x; }

void AddCandidate(const Eigen::Vector3d& s, SunEstimate* e) {
  if (e->n_candidates < 4) e->candidates[static_cast<std::size_t>(e->n_candidates++)] = s;
}

}  // namespace

SunEstimate ModelEstimator::EstimateThreeCells(const sensor::Currents& currents,
                                               int excluded_face) const {
  SunEstimate e;
  LitReadings r;
  if (!ReadCurrentsExcluding(currents, sensor_.params().i_max, excluded_face, &e, &r)) return e;
  if (r.count == 3) {
    ClosedForm(r, &e);  // the three lit faces' equations: unique
  } else if (r.count == 2) {
    TwoFacesWithout(r.g, r.faces[0], r.faces[1], excluded_face, &e);
  } else {
    OneFaceWithout(r.g, r.faces[0], excluded_face, &e);
  }
  e.residual = ModelResidual(sensor_, currents, e.sun_S, excluded_face);
  if (e.residual <= consistency_tolerance_) return e;
  const bool unique = e.unique;
  const double spread = e.spread_rad;
  Search(currents, &e, excluded_face);
  if (e.ok() && !unique) {
    e.unique = false;  // the search gives its best fit; the closed form found several
    e.spread_rad = spread;
  }
  return e;
}

bool ModelEstimator::FaceDark(const Eigen::Vector3d& s, int n) const {
  const double k = sensor_.IlluminationFromCosAlpha(s.x());
  return sensor_.normals()[static_cast<std::size_t>(n)].dot(s) <=
         sensor_.cos_eps_pr() + tolerance_ / std::max(k, 1e-6);
}

void ModelEstimator::TwoFacesWithout(const std::array<double, 4>& g, int a, int b, int x,
                                     SunEstimate* e) const {
  if (Opposite(a, b)) {
    OppositeFacesWithout(g, a, b, x, e);
    return;
  }
  const Eigen::Vector2d& ua = u_[static_cast<std::size_t>(a)];
  const Eigen::Vector2d& ub = u_[static_cast<std::size_t>(b)];
  const double ga = g[static_cast<std::size_t>(a)], gb = g[static_cast<std::size_t>(b)];
  std::array<double, 6> roots{};
  double best_x = 0.0;
  const int n_roots = TwoFaceRoots(ga, gb, &roots, &best_x);
  const auto make = [&](double xr) {
    const double k = std::max(sensor_.IlluminationFromCosAlpha(xr), 1e-300);
    const double ca = (ga / k - xr * sensor_.cos_beta()) / sensor_.sin_beta();
    const double cb = (gb / k - xr * sensor_.cos_beta()) / sensor_.sin_beta();
    Eigen::Vector2d w = ca * ua + cb * ub;
    const double sin_alpha = std::sqrt(std::max(0.0, 1.0 - xr * xr));
    if (w.norm() > 0.0) w *= sin_alpha / w.norm();  // with noise |w| ≠ sin α: keep α
    return UnitOrBoresight(Eigen::Vector3d(xr, w.x(), w.y()));
  };
  // Every root that keeps the third face dark is a candidate, the excluded face lit or not.
  const int c = ThirdFace(a, b, x);
  for (int q = 0; q < n_roots; ++q) {
    const Eigen::Vector3d s = make(roots[static_cast<std::size_t>(q)]);
    if (FaceDark(s, c)) AddCandidate(s, e);
  }
  if (e->n_candidates == 0) AddCandidate(make(best_x), e);  // noise: the nearest fit
  PickNearestBoresightOf(e);
}

void ModelEstimator::OppositeFacesWithout(const std::array<double, 4>& g, int a, int b, int x,
                                          SunEstimate* e) const {
  // n_a,b = (cos β, ±sin β u_a): the sum and difference of the two lit equations give
  // K X = (g_a + g_b) / (2 cos β) and K w·u_a = (g_a − g_b) / (2 sin β); X K(X) grows with X,
  // so X is one root; the component across u_a is ±√(1 − X² − (w·u_a)²).
  const double ga = g[static_cast<std::size_t>(a)], gb = g[static_cast<std::size_t>(b)];
  const double kx = (ga + gb) / (2.0 * sensor_.cos_beta());
  const auto below = [&](double xr) { return xr * sensor_.IlluminationFromCosAlpha(xr) < kx; };
  const double xr = below(1.0) ? 1.0 : BisectEdge(below, 0.0, 1.0);
  const double k = std::max(sensor_.IlluminationFromCosAlpha(xr), 1e-300);
  const double along = (ga - gb) / (2.0 * sensor_.sin_beta() * k);
  const double across = std::sqrt(std::max(0.0, 1.0 - xr * xr - along * along));
  const int c = ThirdFace(a, b, x);
  const Eigen::Vector3d plus = FromAzimuthPlane(a, xr, along, across);
  const Eigen::Vector3d minus = FromAzimuthPlane(a, xr, along, -across);
  if (FaceDark(plus, c)) AddCandidate(plus, e);
  if (FaceDark(minus, c) && across > 0.0) AddCandidate(minus, e);
  if (e->n_candidates == 0) {  // noise: the one nearer keeping the third face dark
    const Eigen::Vector3d& nc = sensor_.normals()[static_cast<std::size_t>(c)];
    AddCandidate(nc.dot(plus) < nc.dot(minus) ? plus : minus, e);
  }
  PickNearestBoresightOf(e);
}

bool ModelEstimator::ArcPoint(int a, double g, int x, double psi, Eigen::Vector3d* s) const {
  // s(ρ) = cos ρ n + sin ρ (cos ψ e1 + sin ψ e2), e1 away from the boresight in the face's
  // azimuth plane, e2 across it; ρ the first root of K(X(ρ)) cos ρ = g.
  const Eigen::Vector3d& n = sensor_.normals()[static_cast<std::size_t>(a)];
  const Eigen::Vector2d& u = u_[static_cast<std::size_t>(a)];
  const Eigen::Vector3d e1(-sensor_.sin_beta(), sensor_.cos_beta() * u.x(),
                           sensor_.cos_beta() * u.y());
  const Eigen::Vector3d e2(0.0, -u.y(), u.x());
  const Eigen::Vector3d t = std::cos(psi) * e1 + std::sin(psi) * e2;
  const auto at = [&](double rho) {
    return Eigen::Vector3d(std::cos(rho) * n + std::sin(rho) * t);
  };
  const auto excess = [&](double rho) {
    return sensor_.IlluminationFromCosAlpha(at(rho).x()) * std::cos(rho) - g;
  };
  double lo = 0.0;
  bool found = false;
  for (int k = 1; k <= kRhoSamples && !found; ++k) {
    const double rho = kHalfPi * k / kRhoSamples;
    if (excess(rho) > 0.0) {
      lo = rho;
    } else {
      found = excess(lo) > 0.0;
      if (found) lo = IllinoisRoot(excess, lo, rho);
    }
  }
  *s = UnitOrBoresight(at(lo));
  if (!found) return false;
  // In view, the lit face itself on the lit side of its cut-off, the others dark.
  bool fits = s->x() > 0.0 && n.dot(*s) >= sensor_.cos_eps_pr();
  for (int m = 0; m < 4; ++m) fits = fits && (m == a || m == x || FaceDark(*s, m));
  return fits;
}

void ModelEstimator::OneFaceWithout(const std::array<double, 4>& g, int a, int x,
                                    SunEstimate* e) const {
  const double ga = g[static_cast<std::size_t>(a)];
  // Sample the level curve around the normal, take the longest run of fits (cyclic in ψ),
  // refine its two ends. With the opposite face excluded this is the four-cell arc (that
  // face cannot be lit with both neighbours dark); with a neighbour excluded the arc runs on
  // past its cut-off.
  std::array<bool, kArcSamples> fits{};
  Eigen::Vector3d s;
  const auto psi_of = [](int k) { return kTwoPi * k / kArcSamples - kPi; };
  for (int k = 0; k < kArcSamples; ++k)
    fits[static_cast<std::size_t>(k)] = ArcPoint(a, ga, x, psi_of(k), &s);
  int best_start = -1, best_length = 0;
  for (int k = 0; k < kArcSamples; ++k) {
    const auto at = [&](int j) {
      return fits[static_cast<std::size_t>((j + kArcSamples) % kArcSamples)];
    };
    if (!at(k) || at(k - 1)) continue;  // a run starts at k
    int length = 0;
    while (length < kArcSamples && at(k + length)) ++length;
    if (length > best_length) best_start = k, best_length = length;
  }
  if (best_start < 0) {
    // Every sample fits (a closed curve) or none does (noise): the four-cell arc's answer.
    OneFace(g, a, e);
    return;
  }
  const auto inside = [&](double psi) { return ArcPoint(a, ga, x, psi, &s); };
  const double first = psi_of(best_start), last = psi_of(best_start + best_length - 1);
  const double start = BisectEdge(inside, first, first - kTwoPi / kArcSamples);
  const double end = BisectEdge(inside, last, last + kTwoPi / kArcSamples);
  e->n_candidates = 0;
  ArcPoint(a, ga, x, start, &s);
  AddCandidate(s, e);
  ArcPoint(a, ga, x, end, &s);
  AddCandidate(s, e);
  ArcPoint(a, ga, x, 0.5 * (start + end), &e->sun_S);
  e->unique = false;
  e->arc = true;
  e->spread_rad = LargestPairAngle(*e);
  double length = 0.0;  // the polyline through 32 points of the arc
  Eigen::Vector3d prev = e->candidates[0];
  for (int k = 1; k <= 32; ++k) {
    ArcPoint(a, ga, x, start + (end - start) * k / 32.0, &s);
    length += AngleBetween(prev, s);
    prev = s;
  }
  e->arc_length_rad = length;
}

}  // namespace heliotrope::estimation

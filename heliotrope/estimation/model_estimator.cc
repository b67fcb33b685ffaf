#include "heliotrope/estimation/model_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "heliotrope/math/angles.h"
#include "heliotrope/math/roots.h"

namespace heliotrope::estimation {
namespace {

constexpr int kGrid = 16;        // samples of X = cos α over the shaded band
double MaxPairAngle(const SunEstimate& e) {
  double spread = 0.0;
  for (int i = 0; i < e.n_candidates; ++i) {
    for (int j = i + 1; j < e.n_candidates; ++j) {
      spread = std::max(spread, AngleBetween(e.candidates[static_cast<std::size_t>(i)],
                                             e.candidates[static_cast<std::size_t>(j)]));
    }
  }
  return spread;
}

// The d in the square |d_i| <= radius that minimises max_n (r_n + J_n·d), the largest of four
// affine functions: a corner of the square, a point where two of them are equal on its edge,
// or one where three are equal inside it.
Eigen::Vector2d MinimaxStep(const std::array<double, 4>& r, const std::array<Eigen::Vector2d, 4>& j,
                            double radius) {
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  double best_value = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Eigen::Vector2d& d) {
    if (!(std::abs(d.x()) <= radius * (1.0 + 1e-12) && std::abs(d.y()) <= radius * (1.0 + 1e-12)))
      return;
    double value = r[0] + j[0].dot(d);
    for (std::size_t n = 1; n < 4; ++n) value = std::max(value, r[n] + j[n].dot(d));
    if (value < best_value) best_value = value, best = d;
  };
  for (double x : {-radius, radius}) {
    for (double y : {-radius, radius}) consider({x, y});
  }
  for (std::size_t a = 0; a < 4; ++a) {
    for (std::size_t b = a + 1; b < 4; ++b) {
      // (J_a − J_b)·d = r_b − r_a on each edge of the square.
      const Eigen::Vector2d w = j[a] - j[b];
      const double rhs = r[b] - r[a];
      for (double edge : {-radius, radius}) {
        if (w.y() != 0.0) consider({edge, (rhs - w.x() * edge) / w.y()});
        if (w.x() != 0.0) consider({(rhs - w.y() * edge) / w.x(), edge});
      }
      for (std::size_t c = b + 1; c < 4; ++c) {
        Eigen::Matrix2d m;
        m << w.transpose(), (j[a] - j[c]).transpose();
        const double det = m.determinant();
        if (std::abs(det) > 1e-300) consider(m.inverse() * Eigen::Vector2d(rhs, r[c] - r[a]));
      }
    }
  }
  return best;
}

// A unique answer of the search: the fit `s` with its residual.
void SetUniqueFit(const Eigen::Vector3d& s, double residual, SunEstimate* e) {
  e->sun_S = s;
  e->residual = residual;
  e->candidates[0] = s;
  e->n_candidates = 1;
  e->unique = true;
  e->spread_rad = 0.0;
  e->arc = false;
  e->arc_length_rad = 0.0;
}

// No direction fits within the tolerance: the boresight, with the best fit's residual.
void SetInconsistent(double residual, SunEstimate* e) {
  const int lit = e->lit;
  *e = SunEstimate{};
  e->status = EstimateStatus::kInconsistent;
  e->lit = lit;
  e->residual = residual;
}

// Two lit faces at X = cos α, with the shading K(X): the components c_n = (g_n / K − X cos β)
// / sin β of (Y, Z) along the faces' azimuth directions.
void TwoFaceCoefficients(const sensor::PyramidSensor& sensor, double ga, double gb, double x,
                         double* ca, double* cb) {
  const double k = std::max(sensor.IlluminationFromCosAlpha(x), 1e-300);
  *ca = (ga / k - x * sensor.cos_beta()) / sensor.sin_beta();
  *cb = (gb / k - x * sensor.cos_beta()) / sensor.sin_beta();
}

// f(X) = c_a² + c_b² − (1 − X²): zero where the two faces' equations meet the unit sphere.
double TwoFaceMismatch(const sensor::PyramidSensor& sensor, double ga, double gb, double x) {
  double ca, cb;
  TwoFaceCoefficients(sensor, ga, gb, x, &ca, &cb);
  return ca * ca + cb * cb - (1.0 - x * x);
}

// One lit face with reading g at X: the component c along the face's azimuth, and the
// returned t² = 1 − X² − c² across it (negative where no point fits).
double ArcAcross(const sensor::PyramidSensor& sensor, double g, double x, double* c) {
  const double k = std::max(sensor.IlluminationFromCosAlpha(x), 1e-300);
  *c = (g / k - x * sensor.cos_beta()) / sensor.sin_beta();
  return 1.0 - x * x - *c * *c;
}

// The pick among the candidates: the one nearest the boresight; with its spread and whether
// the candidates are one direction.
void PickNearestBoresight(SunEstimate* e) {
  int pick = 0;
  for (int i = 1; i < e->n_candidates; ++i) {
    if (e->candidates[static_cast<std::size_t>(i)].x() >
        e->candidates[static_cast<std::size_t>(pick)].x())
      pick = i;
  }
  e->sun_S = e->candidates[static_cast<std::size_t>(pick)];
  e->spread_rad = MaxPairAngle(*e);
  e->unique = e->n_candidates == 1 || e->spread_rad < 1e-9;
}

}  // namespace

ModelEstimator::ModelEstimator(const sensor::PyramidSensor& sensor, double consistency_tolerance,
                               double tolerance)
    : sensor_(sensor), consistency_tolerance_(consistency_tolerance), tolerance_(tolerance) {
  ValidateConsistencyTolerance(consistency_tolerance);
  u_ = {Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1), Eigen::Vector2d(1, 0),
        Eigen::Vector2d(-1, 0)};
  // The search grid: rings evenly spaced in α out to α_M, then in K (1 − k/10, down to 0 at
  // 90°), where the currents fall fast with α; 24 azimuths each, every other ring turned by
  // half a step.
  const double tan_beta = std::tan(sensor_.params().beta);
  const double k_numerator = 1.0 + tan_beta * std::tan(sensor_.params().alpha_m);
  std::size_t m = 0;
  for (int ring = 0; ring < kUnshadedRings + kShadedRings; ++ring) {
    double alpha = kHalfPi;
    if (ring < kUnshadedRings) {
      alpha = sensor_.params().alpha_m * (ring + 1) / kUnshadedRings;
    } else if (ring + 1 < kUnshadedRings + kShadedRings) {
      const double k = 1.0 - static_cast<double>(ring + 1 - kUnshadedRings) / kShadedRings;
      alpha = std::atan((k_numerator / k - 1.0) / tan_beta);
    }
    for (int j = 0; j < kAzimuths; ++j)
      grid_[m++] = SunFromAngles(alpha, kTwoPi * (j + 0.5 * (ring % 2)) / kAzimuths);
  }
}

Eigen::Vector3d ModelEstimator::FromAzimuthPlane(int face, double x, double along,
                                                 double across) const {
  const Eigen::Vector2d& u = u_[static_cast<std::size_t>(face)];
  const Eigen::Vector2d perp(-u.y(), u.x());
  const Eigen::Vector2d w = along * u + across * perp;
  return UnitOrBoresight(Eigen::Vector3d(x, w.x(), w.y()));
}

SunEstimate ModelEstimator::Estimate(const sensor::Currents& currents) const {
  SunEstimate e;
  LitReadings readings;
  if (!ReadCurrents(currents, sensor_.params().i_max, &e, &readings)) return e;
  ClosedForm(readings, &e);
  e.residual = ModelResidual(sensor_, currents, e.sun_S);
  if (e.residual > consistency_tolerance_) Search(currents, &e, -1);
  return e;
}

ModelEstimator::Fit ModelEstimator::Evaluate(const sensor::Currents& currents,
                                             const Eigen::Vector3d& s, int excluded) const {
  const FaceMisses m = ModelFaceMisses(sensor_, currents, s, excluded);
  Fit f{s, 0.0, 0.0};
  for (std::size_t n = 0; n < 4; ++n) {
    const double r = std::min(m.lit[n], m.dark[n]);
    f.max = std::max(f.max, r);
    f.sum += r;
  }
  return f;
}

ModelEstimator::Fit ModelEstimator::Refine(const sensor::Currents& currents, Fit x,
                                           double* radius_io, double last_radius,
                                           int iterations, int excluded) const {
  // Sequential linear programming: linearise each face's residual about x in the tangent
  // plane, r_n + J_n·d, and step to the d within |d_i| <= radius that minimises the largest;
  // keep the step if the residual falls (and widen the radius), else narrow it. Unlike a
  // compass search it follows the narrow valleys where two or three faces' residuals are
  // equal. Where the largest is a dark face's reading (flat: a plateau), a second step takes
  // that face's lit state instead, which is how the search leaves the plateau.
  double& radius = *radius_io;
  for (int k = 0; k < iterations && radius > last_radius; ++k) {
    const Eigen::Vector3d t1 = x.s.unitOrthogonal();
    const Eigen::Vector3d t2 = x.s.cross(t1);
    const double h = std::min(1e-6, 0.1 * radius);
    const FaceMisses m = ModelFaceMisses(sensor_, currents, x.s, excluded);
    std::array<FaceMisses, 4> around;  // at +h t1, −h t1, +h t2, −h t2
    for (std::size_t q = 0; q < 4; ++q) {
      const Eigen::Vector3d t = (q < 2 ? t1 : t2) * (q % 2 == 0 ? h : -h);
      around[q] = ModelFaceMisses(sensor_, currents, UnitOrBoresight(x.s + t), excluded);
    }
    std::array<double, 4> r, r_lit;
    std::array<Eigen::Vector2d, 4> j, j_lit;
    bool plateau = false;
    for (std::size_t n = 0; n < 4; ++n) {
      const bool lit = m.lit[n] <= m.dark[n];
      const Eigen::Vector2d g_lit((around[0].lit[n] - around[1].lit[n]) / (2.0 * h),
                                  (around[2].lit[n] - around[3].lit[n]) / (2.0 * h));
      const Eigen::Vector2d g_dark((around[0].dark[n] - around[1].dark[n]) / (2.0 * h),
                                   (around[2].dark[n] - around[3].dark[n]) / (2.0 * h));
      r[n] = lit ? m.lit[n] : m.dark[n];
      j[n] = lit ? g_lit : g_dark;
      const bool switch_face = !lit && m.dark[n] >= x.max;
      plateau = plateau || switch_face;
      r_lit[n] = switch_face ? m.lit[n] : r[n];
      j_lit[n] = switch_face ? g_lit : j[n];
    }
    const auto step = [&](const Eigen::Vector2d& d) {
      return Evaluate(currents, UnitOrBoresight(x.s + d.x() * t1 + d.y() * t2), excluded);
    };
    Fit trial = step(MinimaxStep(r, j, radius));
    if (plateau) {
      const Fit other = step(MinimaxStep(r_lit, j_lit, radius));
      if (other.Better(trial)) trial = other;
    }
    if (trial.max < x.max) {
      x = trial;
      radius *= 2.0;
    } else {
      radius *= 0.25;
    }
  }
  return x;
}

int ModelEstimator::SearchStarts(const sensor::Currents& currents,
                                 const Eigen::Vector3d& closed_form,
                                 std::array<Fit, kSearchStarts>* starts_out, int excluded) const {
  std::array<double, kGridPoints> grid_max, grid_sum;
  for (std::size_t m = 0; m < kGridPoints; ++m) {
    const Fit f = Evaluate(currents, grid_[m], excluded);
    grid_max[m] = f.max;
    grid_sum[m] = f.sum;
  }
  // Starts: the closed form's answer, the boresight, and the best grid points at least two
  // ring steps from each other (ordered by the largest face's residual, then by the sum, which
  // tells apart the points of a plateau where a dark face's residual is its reading).
  std::array<Fit, kSearchStarts>& starts = *starts_out;
  starts[0] = Evaluate(currents, closed_form, excluded);
  starts[1] = Evaluate(currents, Eigen::Vector3d::UnitX(), excluded);
  int n_starts = 2;
  const double ring_step = sensor_.params().alpha_m / kUnshadedRings;
  const double separation = std::cos(2.0 * ring_step);
  for (int k = 0; k + 2 < kSearchStarts; ++k) {
    int best = -1;
    for (std::size_t m = 0; m < kGridPoints; ++m) {
      if (best >= 0) {
        const auto b = static_cast<std::size_t>(best);
        if (grid_max[m] > grid_max[b] || (grid_max[m] == grid_max[b] && grid_sum[m] >= grid_sum[b]))
          continue;
      }
      bool apart = true;
      for (int q = 2; q < n_starts; ++q)
        apart = apart && grid_[m].dot(starts[static_cast<std::size_t>(q)].s) < separation;
      if (apart) best = static_cast<int>(m);
    }
    if (best < 0) break;
    const auto b = static_cast<std::size_t>(best);
    starts[static_cast<std::size_t>(n_starts++)] = {grid_[b], grid_max[b], grid_sum[b]};
  }
  return n_starts;
}

void ModelEstimator::Search(const sensor::Currents& currents, SunEstimate* e, int excluded) const {
  std::array<Fit, kSearchStarts> starts;
  const int n_starts = SearchStarts(currents, e->sun_S, &starts, excluded);
  // A local search from every start to 1 mrad, then on from the best. (The closed form's
  // answer is a start, and the search only takes steps that lower the residual: the best fit
  // is never worse than that answer.)
  const double ring_step = sensor_.params().alpha_m / kUnshadedRings;
  Fit best;
  double best_radius = 0.0;
  for (int k = 0; k < n_starts; ++k) {
    double radius = ring_step;
    const Fit f =
        Refine(currents, starts[static_cast<std::size_t>(k)], &radius, 1e-3, 15, excluded);
    if (k == 0 || f.Better(best)) best = f, best_radius = radius;
  }
  best = Refine(currents, best, &best_radius, 1e-10, 60, excluded);
  if (best.max <= consistency_tolerance_) {
    SetUniqueFit(best.s, best.max, e);
  } else {
    SetInconsistent(best.max, e);
  }
}

void ModelEstimator::ClosedForm(const LitReadings& readings, SunEstimate* out) const {
  SunEstimate& e = *out;
  const std::array<double, 4>& g = readings.g;
  const std::array<int, 4>& lit = readings.faces;
  if (e.lit >= 3) {
    // n_n · v = g_n on the lit faces; K only scales v.
    const Eigen::Vector3d v = LitFacesSolution(sensor_, readings);
    e.sun_S = UnitOrBoresight(v);
    e.candidates[0] = e.sun_S;
    e.n_candidates = 1;
    return;
  }
  if (e.lit == 2) {
    TwoFaces(g, lit[0], lit[1], &e);
  } else {
    OneFace(g, lit[0], &e);
  }
}

void ModelEstimator::TwoFaces(const std::array<double, 4>& g, int a, int b, SunEstimate* e) const {
  const Eigen::Vector2d& ua = u_[static_cast<std::size_t>(a)];
  const Eigen::Vector2d& ub = u_[static_cast<std::size_t>(b)];
  const double ga = g[static_cast<std::size_t>(a)], gb = g[static_cast<std::size_t>(b)];
  if (std::abs(ua.dot(ub)) > 0.5) {
    // Opposite faces lit, the others dark: no direction gives that (docs/specification.md §3: two
    // lit faces are always adjacent). The nearest fit: the plane of the two normals.
    e->sun_S = UnitOrBoresight(ga * sensor_.normals()[static_cast<std::size_t>(a)] +
                               gb * sensor_.normals()[static_cast<std::size_t>(b)]);
    e->candidates[0] = e->sun_S;
    e->n_candidates = 1;
    return;
  }
  std::array<double, 6> roots{};
  double best_x = 0.0;
  const int n_roots = TwoFaceRoots(ga, gb, &roots, &best_x);
  // Keep the roots with both other faces dark (within the tolerance, in cosine units).
  const double cb = sensor_.cos_beta(), sb = sensor_.sin_beta(), c_pr = sensor_.cos_eps_pr();
  const double tol = tolerance_;
  const auto make = [&](double x) {
    double ca, cbv;
    TwoFaceCoefficients(sensor_, ga, gb, x, &ca, &cbv);
    const double s = std::sqrt(std::max(0.0, 1.0 - x * x));
    Eigen::Vector2d w = ca * ua + cbv * ub;
    // With noise |w| ≠ sin α: keep the direction of w and the boresight angle.
    if (w.norm() > 0.0) w *= s / w.norm();
    return Eigen::Vector3d(x, w.x(), w.y());
  };
  for (int r = 0; r < n_roots; ++r) {
    const double x = roots[static_cast<std::size_t>(r)];
    double ca, cbv;
    TwoFaceCoefficients(sensor_, ga, gb, x, &ca, &cbv);
    const double k = sensor_.IlluminationFromCosAlpha(x);
    const bool dark = x * cb - sb * ca <= c_pr + tol / std::max(k, 1e-6) &&
                      x * cb - sb * cbv <= c_pr + tol / std::max(k, 1e-6);
    if (dark && e->n_candidates < 4)
      e->candidates[static_cast<std::size_t>(e->n_candidates++)] = make(x).normalized();
  }
  if (e->n_candidates == 0) {
    // Nothing fits exactly (noise): the grid point nearest a fit.
    e->candidates[0] = make(best_x).normalized();
    e->n_candidates = 1;
  }
  PickNearestBoresight(e);
}

int ModelEstimator::TwoFaceRoots(double ga, double gb, std::array<double, 6>* roots_out,
                                 double* best_x_out) const {
  const double cb = sensor_.cos_beta(), sb = sensor_.sin_beta();
  const auto f = [&](double x) { return TwoFaceMismatch(sensor_, ga, gb, x); };
  std::array<double, 6>& roots = *roots_out;
  int n_roots = 0;
  const auto add = [&](double x) {
    if (n_roots < static_cast<int>(roots.size())) roots[static_cast<std::size_t>(n_roots++)] = x;
  };
  // Unshaded, X ≥ cos α_M: (1 + cos²β) X² − 2 cos β (g_a + g_b) X + g_a² + g_b² − sin²β = 0.
  const double x_m = std::cos(sensor_.params().alpha_m);
  {
    const double qa = 1.0 + cb * cb, qb = -2.0 * cb * (ga + gb), qc = ga * ga + gb * gb - sb * sb;
    double disc = qb * qb - 4.0 * qa * qc;
    // A tangent line (the Sun in the plane of the two normals, at α_gr on the diagonal) has a
    // discriminant that rounding can push just below zero: a double root.
    if (disc < 0.0 && disc > -1e-12) disc = 0.0;
    if (disc >= 0.0) {
      const double r = std::sqrt(disc);
      for (double x : {(-qb + r) / (2.0 * qa), (-qb - r) / (2.0 * qa)}) {
        if (x >= x_m && x <= 1.0) add(x);
      }
    }
  }
  // Shaded, 0 < X < cos α_M: sign changes of f on a grid, refined by bisection.
  double best_x = x_m, best_f = std::abs(f(x_m));
  double x_prev = x_m * 1e-6, f_prev = f(x_prev);
  for (int k = 1; k <= kGrid; ++k) {
    const double x = x_m * static_cast<double>(k) / kGrid;
    const double fx = f(x);
    if ((fx > 0.0) != (f_prev > 0.0)) add(IllinoisRoot(f, x_prev, x));
    if (std::abs(fx) < best_f) best_f = std::abs(fx), best_x = x;
    x_prev = x, f_prev = fx;
  }
  *best_x_out = best_x;
  return n_roots;
}

void ModelEstimator::OneFace(const std::array<double, 4>& g, int a, SunEstimate* e) const {
  const double ga = g[static_cast<std::size_t>(a)];
  const double x0 = OneFaceMiddle(ga);
  const double s0 = std::sqrt(std::max(0.0, 1.0 - x0 * x0));
  e->sun_S = FromAzimuthPlane(a, x0, s0, 0.0);
  e->unique = false;
  e->arc = true;
  const double x_end = OneFaceArcEnd(ga, x0);
  double c_end;
  const double t_end = std::sqrt(std::max(0.0, ArcAcross(sensor_, ga, x_end, &c_end)));
  e->candidates[0] = FromAzimuthPlane(a, x_end, c_end, t_end);
  e->candidates[1] = FromAzimuthPlane(a, x_end, c_end, -t_end);
  e->n_candidates = 2;
  e->spread_rad = AngleBetween(e->candidates[0], e->candidates[1]);
  // Length: twice the polyline from the middle to one end.
  double length = 0.0;
  Eigen::Vector3d prev = e->sun_S;
  for (int k = 1; k <= 16; ++k) {
    const double x = x0 + (x_end - x0) * k / 16.0;
    double c;
    const double t = std::sqrt(std::max(0.0, ArcAcross(sensor_, ga, x, &c)));
    const Eigen::Vector3d p = FromAzimuthPlane(a, x, c, t);
    length += AngleBetween(prev, p);
    prev = p;
  }
  e->arc_length_rad = 2.0 * length;
}

double ModelEstimator::OneFaceMiddle(double ga) const {
  const double cb = sensor_.cos_beta(), sb = sensor_.sin_beta();
  const double beta = sensor_.params().beta;
  // The middle of the arc: on the face's azimuth, K(α) cos(α − β) = g with α ≥ β; this is
  // decreasing in α there, from K(β) down to 0 at 90°.
  const auto h = [&](double x) {
    const double s = std::sqrt(std::max(0.0, 1.0 - x * x));
    return sensor_.IlluminationFromCosAlpha(x) * (x * cb + s * sb) - ga;
  };
  const double x_beta = std::cos(beta);
  return h(x_beta) <= 0.0 ? x_beta : IllinoisRoot(h, 1e-12, x_beta);
}

double ModelEstimator::OneFaceArcEnd(double ga, double x0) const {
  // Along the arc, for each X: n_a·s = g/K gives the component c along the face's azimuth and
  // t = √(1 − X² − c²) across it; the neighbours stay dark while |t| ≤ (cos ε_PR − X cos β)/sin β.
  const double cb = sensor_.cos_beta(), sb = sensor_.sin_beta(), c_pr = sensor_.cos_eps_pr();
  const auto slack = [&](double x) {  // > 0 while the point is on the arc
    double c;
    const double t2 = ArcAcross(sensor_, ga, x, &c);
    if (t2 < 0.0) return -1.0;
    return (c_pr - x * cb) / sb - std::sqrt(t2);
  };
  // The arc runs from X0 to the X where the slack reaches zero, on whichever side has t² ≥ 0.
  const double step = 1e-3;
  const double side_probe = std::max(1e-9, x0 - step);
  double c_tmp;
  const bool towards_horizon = ArcAcross(sensor_, ga, side_probe, &c_tmp) >= 0.0;
  double inside = x0, outside = x0;
  bool found = false;
  for (int k = 1; k <= 64; ++k) {  // walk in X in steps of 1/64 of the range
    const double x = towards_horizon ? x0 - x0 * k / 64.0 : x0 + (1.0 - x0) * k / 64.0;
    if (slack(x) <= 0.0) {
      outside = x;
      found = true;
      break;
    }
    inside = x;
  }
  return found ? IllinoisRoot(slack, inside, outside) : inside;
}

}  // namespace heliotrope::estimation

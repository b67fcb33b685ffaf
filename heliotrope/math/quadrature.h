#pragma once
// Gauss–Legendre rules and an adaptive Gauss–Kronrod integrator. Header-only; the rules are
// computed once (Newton on the Legendre recurrence, to the last bit) and then shared,
// read-only, by every thread.

#include <array>
#include <cmath>

namespace heliotrope {

/// The N-point Gauss–Legendre rule on [−1, 1]: nodes in increasing order and their weights.
/// Exact for polynomials of degree 2N − 1.
template <int N>
struct GaussLegendre {
  static_assert(N >= 1 && N <= 64);
  std::array<double, N> nodes{};
  std::array<double, N> weights{};

  static const GaussLegendre& Get() {
    static const GaussLegendre rule = Make();
    return rule;
  }

 private:
  static GaussLegendre Make() {
    GaussLegendre rule;
    for (int i = 0; i < N; ++i) {
      // Tricomi's first guess for the i-th largest root, then Newton.
      double z = std::cos(3.14159265358979323846 * (i + 0.75) / (N + 0.5));
      double derivative = 1.0;
      for (int iteration = 0; iteration < 100; ++iteration) {
        double p = 1.0, p_previous = 0.0;
        for (int j = 0; j < N; ++j) {
          const double p_next = ((2.0 * j + 1.0) * z * p - j * p_previous) / (j + 1.0);
          p_previous = p;
          p = p_next;
        }
        derivative = N * (z * p - p_previous) / (z * z - 1.0);
        const double step = p / derivative;
        z -= step;
        if (std::abs(step) <= 1e-17) break;
      }
      rule.nodes[N - 1 - i] = z;
      rule.weights[N - 1 - i] = 2.0 / ((1.0 - z * z) * derivative * derivative);
    }
    return rule;
  }
};

/// ∫ f over [a, b] by the N-point Gauss–Legendre rule.
template <int N, typename F>
double IntegrateGauss(F&& f, double a, double b) {
  const auto& rule = GaussLegendre<N>::Get();
  const double centre = 0.5 * (a + b), half = 0.5 * (b - a);
  double sum = 0.0;
  for (int i = 0; i < N; ++i) sum += rule.weights[i] * f(centre + half * rule.nodes[i]);
  return sum * half;
}

namespace quadrature_detail {

// The 15-point Kronrod extension of the 7-point Gauss rule (nodes ≥ 0; the rule is symmetric).
inline constexpr double kKronrodNodes[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
inline constexpr double kKronrodWeights[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
// Gauss weights of the 7-point rule, at the Kronrod nodes 1, 3, 5 and 7 (the centre).
inline constexpr double kGaussWeights[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

template <typename F>
double Adapt(F& f, double a, double b, double tolerance, int depth) {
  const double centre = 0.5 * (a + b), half = 0.5 * (b - a);
  const double f_centre = f(centre);
  double kronrod = f_centre * kKronrodWeights[7], gauss = f_centre * kGaussWeights[3];
  for (int j = 0; j < 7; ++j) {
    const double pair = f(centre - half * kKronrodNodes[j]) + f(centre + half * kKronrodNodes[j]);
    kronrod += kKronrodWeights[j] * pair;
    if (j % 2 == 1) gauss += kGaussWeights[j / 2] * pair;
  }
  if (std::abs((kronrod - gauss) * half) <= tolerance || depth >= 48) return kronrod * half;
  // Each half keeps the whole tolerance: a jump inside an interval is then resolved in a
  // number of halvings that grows with log(1/tolerance), not without bound.
  return Adapt(f, a, centre, tolerance, depth + 1) + Adapt(f, centre, b, tolerance, depth + 1);
}

}  // namespace quadrature_detail

/// ∫ f over [a, b], adaptively: the interval is first cut into `pieces` equal parts (so that a
/// feature narrower than a part is not missed by the first rule), and each part is halved
/// until the 15-point Kronrod and 7-point Gauss rules on it differ by at most `tolerance`
/// (absolute, per part: the total error is about the number of parts times it). For reference
/// integrals in tests and studies, not for per-step code.
template <typename F>
double IntegrateAdaptive(F&& f, double a, double b, double tolerance, int pieces = 1) {
  double sum = 0.0;
  for (int p = 0; p < pieces; ++p) {
    const double lo = a + (b - a) * p / pieces, hi = a + (b - a) * (p + 1) / pieces;
    sum += quadrature_detail::Adapt(f, lo, hi, tolerance, 0);
  }
  return sum;
}

}  // namespace heliotrope

#pragma once
// A root of a continuous function on a bracket: the Illinois variant of regula falsi,
// superlinear where bisection is linear. Header-only, allocation-free.

#include <cmath>

namespace heliotrope {

/// A root of a continuous f on [lo, hi], where f(lo) and f(hi) have opposite signs: at most
/// 40 steps, stopping at a bracket of 1e-15 (or an exact zero); of the bracket's ends, the one
/// where |f| is smaller.
template <typename F>
double IllinoisRoot(F&& f, double lo, double hi) {
  constexpr int kIterations = 40;
  double f_lo = f(lo), f_hi = f(hi);
  int side = 0;
  for (int k = 0; k < kIterations && hi - lo > 1e-15; ++k) {
    double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (fx == 0.0) return x;
    if ((fx > 0.0) == (f_lo > 0.0)) {
      lo = x, f_lo = fx;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = x, f_hi = fx;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return std::abs(f_lo) < std::abs(f_hi) ? lo : hi;
}

}  // namespace heliotrope

#pragma once
// Quantiles for the seeded statistical tests.

#include <cmath>

namespace heliotrope::testing {

/// The quantile of χ² with k degrees of freedom at the standard-normal quantile z (z > 0: an
/// upper quantile, z < 0: a lower one), by the Wilson–Hilferty cube-root approximation:
/// within 0.1% for k ≥ 10 and 1e-4 for k ≥ 100 in the tails these tests use.
inline double ChiSquareQuantile(double k, double z) {
  const double c = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - c + z * std::sqrt(c), 3);
}

}  // namespace heliotrope::testing

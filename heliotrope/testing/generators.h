#pragma once
// RapidCheck generators shared by the property tests: uniform reals and sun directions.

#include <rapidcheck.h>

#include <Eigen/Core>
#include <cmath>

#include "heliotrope/math/angles.h"

namespace heliotrope::testing {

/// A uniform real in [lo, hi], on a grid of 2^30 steps (RapidCheck shrinks it towards lo).
inline rc::Gen<double> UniformReal(double lo, double hi) {
  constexpr int kSteps = 1 << 30;
  // Fixed at the nominal size, so that the first cases are as uniform as the last.
  return rc::gen::map(
      rc::gen::resize(rc::kNominalSize, rc::gen::inRange(0, kSteps + 1)),
      [lo, hi](int k) { return lo + (hi - lo) * (static_cast<double>(k) / kSteps); });
}

/// A unit sun vector with off-boresight angle uniform in [alpha_lo, alpha_hi] (radians) and
/// azimuth uniform in [0, 2π).
inline rc::Gen<Eigen::Vector3d> SunInBand(double alpha_lo, double alpha_hi) {
  return rc::gen::map(
      rc::gen::pair(UniformReal(alpha_lo, alpha_hi), UniformReal(0.0, kTwoPi)),
      [](const std::pair<double, double>& a) { return SunFromAngles(a.first, a.second); });
}

}  // namespace heliotrope::testing

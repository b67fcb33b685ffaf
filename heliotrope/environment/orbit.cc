#include "heliotrope/environment/orbit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::environment {
namespace {

void CheckElements(const OrbitParams& p, double mu_km3_s2) {
  const auto fail = [](const char* field, double value, const char* allowed) {
    throw ParameterError(field, fmt::format("{}", value), allowed);
  };
  if (!(p.semi_major_axis_km > 0.0) || !std::isfinite(p.semi_major_axis_km)) {
    fail("orbit.semi_major_axis_km", p.semi_major_axis_km, "a finite number > 0 (km)");
  }
  if (!(p.eccentricity >= 0.0 && p.eccentricity < 1.0)) {
    fail("orbit.eccentricity", p.eccentricity, "0 <= eccentricity < 1 (an elliptic orbit)");
  }
  const std::pair<const char*, double> angles[] = {
      {"orbit.inclination_rad", p.inclination_rad},
      {"orbit.raan_rad", p.raan_rad},
      {"orbit.arg_periapsis_rad", p.arg_periapsis_rad},
      {"orbit.true_anomaly_rad", p.true_anomaly_rad}};
  for (const auto& [field, value] : angles) {
    if (!std::isfinite(value)) fail(field, value, "a finite angle");
  }
  if (!(mu_km3_s2 > 0.0) || !std::isfinite(mu_km3_s2)) {
    fail("mu_km3_s2", mu_km3_s2, "a finite number > 0 (km^3/s^2)");
  }
}

// [rad] The mean anomaly of true anomaly `nu`, in [-π, π].
double MeanFromTrue(double nu, double e) {
  const double half = 0.5 * WrapPi(nu);
  const double E = 2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(half),
                                    std::sqrt(1.0 + e) * std::cos(half));
  return E - e * std::sin(E);
}

}  // namespace

double BodyMuKm3S2(Body body) { return body == Body::kEarth ? kEarthMuKm3S2 : kMoonMuKm3S2; }
double BodyRadiusKm(Body body) { return body == Body::kEarth ? kEarthRadiusKm : kMoonRadiusKm; }

double SolveKepler(double mean_anomaly_rad, double e) {
  // Reduce to M in [0, π] (f(E) = E - e sin E - M is odd and 2π-periodic in the shift), where
  // the root lies in [M, min(M + e, π)] since f(M) <= 0 <= f(min(M + e, π)).
  const double turn = std::round(mean_anomaly_rad / kTwoPi) * kTwoPi;
  const double reduced = mean_anomaly_rad - turn;  // [-π, π]
  const double sign = reduced < 0.0 ? -1.0 : 1.0;
  const double M = std::abs(reduced);
  double lo = M, hi = std::min(M + e, kPi);
  // Danby's start, E = M + 0.85 e (for M > 0), inside the bracket.
  double E = std::clamp(M + 0.85 * e * (M > 0.0 ? 1.0 : 0.0), lo, hi);
  for (int k = 0; k < 100; ++k) {
    const double f = E - e * std::sin(E) - M;
    if (f == 0.0) break;
    (f > 0.0 ? hi : lo) = E;
    const double next_raw = E - f / (1.0 - e * std::cos(E));
    // A Newton step outside the bracket (far from the root, e near 1) is replaced by bisection.
    const double next = (next_raw > lo && next_raw < hi) ? next_raw : 0.5 * (lo + hi);
    const bool converged = std::abs(next - E) <= 4.0 * std::numeric_limits<double>::epsilon() * E;
    E = next;
    if (converged || hi - lo <= std::numeric_limits<double>::epsilon() * hi) break;
  }
  return turn + sign * E;
}

KeplerOrbit::KeplerOrbit(const OrbitParams& p, double mu_km3_s2) {
  CheckElements(p, mu_km3_s2);
  mu_km3_s2_ = mu_km3_s2;
  a_km_ = p.semi_major_axis_km;
  e_ = p.eccentricity;
  b_km_ = a_km_ * std::sqrt((1.0 - e_) * (1.0 + e_));
  n_rad_s_ = std::sqrt(mu_km3_s2 / (a_km_ * a_km_ * a_km_));
  period_s_ = kTwoPi / n_rad_s_;
  mean_anomaly0_rad_ = MeanFromTrue(p.true_anomaly_rad, e_);
  // The perifocal axes in N: R3(-RAAN) R1(-i) R3(-omega) applied to x and y.
  const double cO = std::cos(p.raan_rad), sO = std::sin(p.raan_rad);
  const double ci = std::cos(p.inclination_rad), si = std::sin(p.inclination_rad);
  const double cw = std::cos(p.arg_periapsis_rad), sw = std::sin(p.arg_periapsis_rad);
  p_N_ = {cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si};
  q_N_ = {-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si};
}

OrbitState KeplerOrbit::At(double t_s) const {
  // The mean anomaly, n t reduced to one turn before it is added (it can be many turns).
  const double advance_rad = n_rad_s_ * t_s;
  const double M =
      mean_anomaly0_rad_ + (advance_rad - std::nearbyint(advance_rad / kTwoPi) * kTwoPi);
  const double E = e_ == 0.0 ? M : SolveKepler(M, e_);  // circular: E = M exactly
  const double cE = std::cos(E), sE = std::sin(E);
  const double E_dot = n_rad_s_ / (1.0 - e_ * cE);  // [rad/s]
  OrbitState state;
  state.r_km = (a_km_ * (cE - e_)) * p_N_ + (b_km_ * sE) * q_N_;
  state.v_km_s = (-a_km_ * sE * E_dot) * p_N_ + (b_km_ * cE * E_dot) * q_N_;
  return state;
}

}  // namespace heliotrope::environment

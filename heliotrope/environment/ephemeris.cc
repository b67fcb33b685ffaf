#include "heliotrope/environment/ephemeris.h"

#include <erfa.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/environment/environment.h"

namespace heliotrope::environment {
namespace {

constexpr double kSecondsPerDay = 86400.0;
constexpr double kKmS = kAuKm / kSecondsPerDay;  // [km/s] per au/d
/// More samples than any run needs (a year at one minute): a guard on the allocation.
constexpr double kMaxSamples = 1e6;

Eigen::Vector3d Row(const double pv[2][3], int row, double scale) {
  return scale * Eigen::Vector3d(pv[row][0], pv[row][1], pv[row][2]);
}

/// [km/s] The Moon's velocity as the central difference of eraMoon98's position over ±h:
/// eraMoon98's own velocity differs from its position's derivative by ~5 mm/s, which a cubic
/// Hermite turns into metres between samples. The difference's own error, |r'''|h²/6, is
/// ~1e-5 mm/s.
Eigen::Vector3d MoonRate(const Instant& t) {
  constexpr double h_s = 30.0;
  double before[2][3], after[2][3];
  eraMoon98(t.tt_jd1, t.tt_jd2 - h_s / kSecondsPerDay, before);
  eraMoon98(t.tt_jd1, t.tt_jd2 + h_s / kSecondsPerDay, after);
  return (Row(after, 0, kAuKm) - Row(before, 0, kAuKm)) / (2 * h_s);
}

}  // namespace

BodyStates GeocentricBodies(const Instant& t) {
  double pvh[2][3], pvb[2][3], pvm[2][3];
  // Status +1 (a date outside 1900..2100) only warns; ParseUtc keeps dates inside.
  eraEpv00(t.tdb_jd1, t.tdb_jd2, pvh, pvb);
  eraMoon98(t.tt_jd1, t.tt_jd2, pvm);
  BodyStates states;
  states.sun_km = Row(pvh, 0, -kAuKm);  // the Sun from the Earth = −(the Earth from the Sun)
  states.sun_km_s = Row(pvh, 1, -kKmS);
  states.moon_km = Row(pvm, 0, kAuKm);
  states.moon_km_s = Row(pvm, 1, kKmS);
  return states;
}

EphemerisTable::EphemerisTable(const Instant& start, double duration_s, double step_s)
    : start_(start), step_s_(step_s) {
  if (!std::isfinite(duration_s) || duration_s < 0.0) {
    throw ParameterError("ephemeris duration_s", fmt::format("{}", duration_s),
                         "a finite duration >= 0 s");
  }
  if (!std::isfinite(step_s) || step_s <= 0.0) {
    throw ParameterError("ephemeris step_s", fmt::format("{}", step_s), "a finite step > 0 s");
  }
  const double intervals = std::max(1.0, std::ceil(duration_s / step_s));
  if (intervals > kMaxSamples) {
    throw ParameterError("ephemeris duration_s / step_s", fmt::format("{}", intervals),
                         "at most 1e6 samples");
  }
  const auto n = static_cast<std::size_t>(intervals);
  samples_.reserve(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    const Instant t = AddSeconds(start, static_cast<double>(k) * step_s);
    samples_.push_back(GeocentricBodies(t));
    samples_.back().moon_km_s = MoonRate(t);
  }
}

namespace {

/// The cubic Hermite through (p0, v0) at s = 0 and (p1, v1) at s = 1, `h` the interval [s]:
/// the position at s and its time derivative.
void Hermite(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
             const Eigen::Vector3d& v1, double h, double s, Eigen::Vector3d& p,
             Eigen::Vector3d& v) {
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  p = h00 * p0 + (h10 * h) * v0 + h01 * p1 + (h11 * h) * v1;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
  const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  v = (d00 / h) * p0 + d10 * v0 + (d01 / h) * p1 + d11 * v1;
}

}  // namespace

BodyStates EphemerisTable::At(double t_s) const {
  const double u = t_s / step_s_;
  const double last = static_cast<double>(samples_.size() - 2);  // the last interval's start
  const std::size_t k = u >= 1.0 ? static_cast<std::size_t>(std::min(std::floor(u), last)) : 0;
  const double s = u - static_cast<double>(k);
  const BodyStates& a = samples_[k];
  const BodyStates& b = samples_[k + 1];
  BodyStates out;
  Hermite(a.sun_km, a.sun_km_s, b.sun_km, b.sun_km_s, step_s_, s, out.sun_km, out.sun_km_s);
  Hermite(a.moon_km, a.moon_km_s, b.moon_km, b.moon_km_s, step_s_, s, out.moon_km,
          out.moon_km_s);
  return out;
}

}  // namespace heliotrope::environment

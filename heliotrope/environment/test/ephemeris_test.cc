// The ephemeris against independent truth: the Astronomical Almanac's low-precision formulas
// for the Sun (0.01° in longitude, 1950..2050) and the Moon (0.3° in longitude, 0.2° in
// latitude, 0.003° in horizontal parallax), written out here. Both are referred to the mean
// equinox and ecliptic of date, so ERFA's vectors (ICRF axes) are rotated to date by the
// IAU 1976 precession (Lieske's angles, also written out here) and the Almanac's Sun carries
// the annual aberration (−20.5″ in longitude). The velocities against the positions' central
// differences; the table against GeocentricBodies between its samples.

#include "heliotrope/environment/ephemeris.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::environment {
namespace {

constexpr double kArcsec = kPi / (180.0 * 3600.0);

double DaysFromJ2000(const Instant& t) { return (t.tt_jd1 - 2451545.0) + t.tt_jd2; }

// ICRF (≈ mean equator and equinox of J2000, to 0.02″) → mean ecliptic and equinox of date.
Eigen::Vector3d EclipticOfDate(const Eigen::Vector3d& v_icrf, const Instant& t) {
  const double T = DaysFromJ2000(t) / 36525.0;
  const double zeta = (2306.2181 * T + 0.30188 * T * T + 0.017998 * T * T * T) * kArcsec;
  const double z = (2306.2181 * T + 1.09468 * T * T + 0.018203 * T * T * T) * kArcsec;
  const double theta = (2004.3109 * T - 0.42665 * T * T - 0.041833 * T * T * T) * kArcsec;
  const double eps = (84381.448 - 46.8150 * T) * kArcsec;  // mean obliquity of date
  using Eigen::AngleAxisd;
  // P = R3(−z) R2(θ) R3(−ζ) in rotations of the axes, i.e. these rotations of the vector.
  const Eigen::Matrix3d P = (AngleAxisd(z, Eigen::Vector3d::UnitZ()) *
                             AngleAxisd(-theta, Eigen::Vector3d::UnitY()) *
                             AngleAxisd(zeta, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  return AngleAxisd(-eps, Eigen::Vector3d::UnitX()) * (P * v_icrf);
}

double WrapDeg(double a) { return std::remainder(a, 360.0); }
double LongitudeDeg(const Eigen::Vector3d& v) { return RadToDeg(std::atan2(v.y(), v.x())); }
double LatitudeDeg(const Eigen::Vector3d& v) { return RadToDeg(std::asin(v.z() / v.norm())); }

struct Ecliptic {
  double longitude_deg, latitude_deg, distance_km;
};

// Astronomical Almanac, "Low-precision formulas for the Sun": apparent longitude (with the
// aberration), mean equinox of date; R in AU.
Ecliptic AlmanacSun(const Instant& t) {
  const double n = DaysFromJ2000(t);
  const double L = 280.460 + 0.9856474 * n;
  const double g = DegToRad(357.528 + 0.9856003 * n);
  const double lambda = L + 1.915 * std::sin(g) + 0.020 * std::sin(2 * g);
  const double R = 1.00014 - 0.01671 * std::cos(g) - 0.00014 * std::cos(2 * g);
  return {lambda, 0.0, R * kAuKm};
}

double SinDeg(double a) { return std::sin(DegToRad(a)); }
double CosDeg(double a) { return std::cos(DegToRad(a)); }

// Astronomical Almanac, "Low-precision formulae for geocentric coordinates of the Moon":
// mean equinox and ecliptic of date; the distance from the horizontal parallax.
Ecliptic AlmanacMoon(const Instant& t) {
  const double T = DaysFromJ2000(t) / 36525.0;
  const double lambda = 218.32 + 481267.881 * T + 6.29 * SinDeg(135.0 + 477198.87 * T) -
                        1.27 * SinDeg(259.3 - 413335.36 * T) +
                        0.66 * SinDeg(235.7 + 890534.22 * T) +
                        0.21 * SinDeg(269.9 + 954397.74 * T) -
                        0.19 * SinDeg(357.5 + 35999.05 * T) -
                        0.11 * SinDeg(186.5 + 966404.03 * T);
  const double beta = 5.13 * SinDeg(93.3 + 483202.02 * T) +
                      0.28 * SinDeg(228.2 + 960400.89 * T) -
                      0.28 * SinDeg(318.3 + 6003.15 * T) -
                      0.17 * SinDeg(217.6 - 407332.21 * T);
  const double parallax = 0.9508 + 0.0518 * CosDeg(135.0 + 477198.87 * T) +
                          0.0095 * CosDeg(259.3 - 413335.36 * T) +
                          0.0078 * CosDeg(235.7 + 890534.22 * T) +
                          0.0028 * CosDeg(269.9 + 954397.74 * T);
  return {lambda, beta, 6378.14 / SinDeg(parallax)};
}

// 2000..2030, the Luna-25 days (lunar orbit insertion on 16 August 2023; 21 August).
const char* const kDates[] = {"2000-01-01T12:00:00Z", "2005-04-10T03:00:00Z",
                              "2010-06-21T18:30:00Z", "2016-10-01T00:00:00Z",
                              "2023-08-16T12:00:00Z", "2023-08-21T12:00:00Z",
                              "2023-08-21T00:00:00Z", "2027-01-15T06:00:00Z",
                              "2030-03-20T12:00:00Z", "2030-12-31T23:00:00Z"};

TEST(Ephemeris, TheSunAgainstTheAlmanacsLowPrecisionFormula) {
  const double kAberrationDeg = 20.496 / 3600.0;
  for (const char* text : kDates) {
    const Instant t = ParseUtc(text);
    const Eigen::Vector3d sun = EclipticOfDate(GeocentricBodies(t).sun_km, t);
    const Ecliptic almanac = AlmanacSun(t);
    const double dlon = WrapDeg(LongitudeDeg(sun) - kAberrationDeg - almanac.longitude_deg);
    std::printf("%s: Sun %+.4f deg in longitude, %+.2e AU in distance\n", text, dlon,
                sun.norm() / kAuKm - almanac.distance_km / kAuKm);
    EXPECT_LT(std::abs(dlon), 0.01) << text;
    EXPECT_LT(std::abs(LatitudeDeg(sun)), 0.001) << text;  // the Sun stays on the ecliptic
    EXPECT_NEAR(sun.norm() / kAuKm, almanac.distance_km / kAuKm, 1e-4) << text;
  }
}

TEST(Ephemeris, TheMoonAgainstTheAlmanacsLowPrecisionFormula) {
  for (const char* text : kDates) {
    const Instant t = ParseUtc(text);
    const Eigen::Vector3d moon = EclipticOfDate(GeocentricBodies(t).moon_km, t);
    const Ecliptic almanac = AlmanacMoon(t);
    const double beta = DegToRad(almanac.latitude_deg), lambda = DegToRad(almanac.longitude_deg);
    const Eigen::Vector3d expected(std::cos(beta) * std::cos(lambda),
                                   std::cos(beta) * std::sin(lambda), std::sin(beta));
    const double separation_deg =
        RadToDeg(std::atan2(moon.normalized().cross(expected).norm(),
                            moon.normalized().dot(expected)));
    std::printf("%s: Moon %.3f deg apart, distance ratio %.4f\n", text, separation_deg,
                moon.norm() / almanac.distance_km);
    EXPECT_LT(separation_deg, 0.3) << text;
    EXPECT_NEAR(moon.norm() / almanac.distance_km, 1.0, 0.01) << text;
  }
}

TEST(Ephemeris, VelocitiesAreThePositionsDerivatives) {
  const Instant t = ParseUtc("2023-08-21T12:00:00Z");
  constexpr double h = 60.0;
  const BodyStates before = GeocentricBodies(AddSeconds(t, -h));
  const BodyStates after = GeocentricBodies(AddSeconds(t, h));
  const BodyStates now = GeocentricBodies(t);
  const Eigen::Vector3d sun_rate = (after.sun_km - before.sun_km) / (2 * h);
  const Eigen::Vector3d moon_rate = (after.moon_km - before.moon_km) / (2 * h);
  EXPECT_LT((sun_rate - now.sun_km_s).norm(), 1e-5 * now.sun_km_s.norm());  // ~30 km/s
  EXPECT_LT((moon_rate - now.moon_km_s).norm(), 1e-4 * now.moon_km_s.norm());  // ~1 km/s
  EXPECT_NEAR(now.sun_km_s.norm(), 29.8, 1.0);
  EXPECT_NEAR(now.moon_km_s.norm(), 1.02, 0.1);
}

struct TableError {
  double sun_m = 0.0, moon_m = 0.0, sun_mm_s = 0.0, moon_mm_s = 0.0;
};

// The largest difference from GeocentricBodies at the quarter points of every interval.
TableError MeasureTable(const Instant& start, double duration_s, double step_s) {
  const EphemerisTable table(start, duration_s, step_s);
  TableError e;
  for (double t_s = 0.25 * step_s; t_s < duration_s; t_s += 0.25 * step_s) {
    const BodyStates a = table.At(t_s);
    const BodyStates b = GeocentricBodies(AddSeconds(start, t_s));
    e.sun_m = std::max(e.sun_m, 1e3 * (a.sun_km - b.sun_km).norm());
    e.moon_m = std::max(e.moon_m, 1e3 * (a.moon_km - b.moon_km).norm());
    e.sun_mm_s = std::max(e.sun_mm_s, 1e6 * (a.sun_km_s - b.sun_km_s).norm());
    e.moon_mm_s = std::max(e.moon_mm_s, 1e6 * (a.moon_km_s - b.moon_km_s).norm());
  }
  return e;
}

TEST(EphemerisTable, BetweenSamplesAtTheDefaultStep) {
  // Ten days from the Luna-25 epoch, and ten around a perigee of the Moon (2030-01-19).
  // Measured (metres, Sun / Moon): 1 h 0.012 / 0.015, 2 h 0.014 / 0.24, 6 h 0.21 / 20,
  // 12 h 3.3 / 310: the step⁴ of a cubic, down to eraEpv00's own velocity-position mismatch.
  for (const char* text : {"2023-08-21T12:00:00Z", "2030-01-14T00:00:00Z"}) {
    for (const double step_s : {3600.0, EphemerisTable::kDefaultStepS, 21600.0}) {
      const TableError e = MeasureTable(ParseUtc(text), 10 * 86400.0, step_s);
      std::printf("%s, step %.0f s: Sun %.3g m, Moon %.3g m; Sun %.3g mm/s, Moon %.3g mm/s\n",
                  text, step_s, e.sun_m, e.moon_m, e.sun_mm_s, e.moon_mm_s);
      if (step_s == EphemerisTable::kDefaultStepS) {
        EXPECT_LT(e.sun_m, 0.05) << text;
        EXPECT_LT(e.moon_m, 0.5) << text;
        EXPECT_LT(e.moon_mm_s, 5.0) << text;  // eraMoon98's velocity against its derivative
      }
    }
  }
}

TEST(EphemerisTable, CoversTheDurationWithAtLeastTwoSamples) {
  const Instant t = ParseUtc("2023-08-21T12:00:00Z");
  const EphemerisTable table(t, 0.0);
  const BodyStates a = table.At(0.0), b = GeocentricBodies(t);
  EXPECT_EQ(a.sun_km, b.sun_km);
  EXPECT_EQ(a.moon_km, b.moon_km);
  const BodyStates c = table.At(60.0), d = GeocentricBodies(AddSeconds(t, 60.0));
  EXPECT_LT((c.moon_km - d.moon_km).norm(), 1e-3);
}

TEST(EphemerisTable, RejectsADurationOrStepThatCannotBeSampled) {
  const Instant t = ParseUtc("2023-08-21T12:00:00Z");
  EXPECT_THROW(EphemerisTable(t, -1.0), ParameterError);
  EXPECT_THROW(EphemerisTable(t, std::nan("")), ParameterError);
  EXPECT_THROW(EphemerisTable(t, 100.0, 0.0), ParameterError);
  EXPECT_THROW(EphemerisTable(t, 100.0, -5.0), ParameterError);
  EXPECT_THROW(EphemerisTable(t, 1e12, 1.0), ParameterError);
}

// At a sample point the cubic's weights are exactly 1 and 0: the sample itself, bit for bit
// (the Moon's velocity there is its position's derivative, within 5 mm/s of eraMoon98's).
RC_GTEST_PROP(EphemerisTableProperty, AtTheSamplesIsTheSamples, ()) {
  const int step_s = *rc::gen::inRange(60, 86401);
  const int intervals = *rc::gen::inRange(1, 9);
  const int k = *rc::gen::inRange(0, intervals + 1);
  const int day = *rc::gen::inRange(1, 29);
  const std::string text =
      "2023-02-" + std::string(day < 10 ? "0" : "") + std::to_string(day) + "T06:30:00Z";
  const Instant start = ParseUtc(text);
  const EphemerisTable table(start, static_cast<double>(intervals) * step_s, step_s);
  const double t_s = static_cast<double>(k) * step_s;
  const BodyStates a = table.At(t_s);
  const BodyStates b = GeocentricBodies(AddSeconds(start, t_s));
  RC_ASSERT(a.sun_km == b.sun_km);
  RC_ASSERT(a.sun_km_s == b.sun_km_s);
  RC_ASSERT(a.moon_km == b.moon_km);
  RC_ASSERT((a.moon_km_s - b.moon_km_s).norm() < 1e-5);
}

}  // namespace
}  // namespace heliotrope::environment

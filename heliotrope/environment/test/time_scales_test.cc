// The time scales against independent truth: the leap-second count (TAI − UTC = 37 s since
// 2017, so TT − UTC = 69.184 s), the J2000.0 epoch (TT 2000-01-01 12:00:00 =
// UTC 11:58:55.816, JD 2451545.0), the almanac's two-term TDB − TT, and strict parsing.

#include "heliotrope/environment/time_scales.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::environment {
namespace {

constexpr double kDay = 86400.0;

double TtMinusUtcS(const Instant& t) {
  return ((t.tt_jd1 - t.utc_jd1) + (t.tt_jd2 - t.utc_jd2)) * kDay;
}
double TdbMinusTtS(const Instant& t) {
  return ((t.tdb_jd1 - t.tt_jd1) + (t.tdb_jd2 - t.tt_jd2)) * kDay;
}

TEST(TimeScales, TtMinusUtcIs69p184SecondsIn2023) {
  // 37 leap seconds (TAI − UTC, IERS Bulletin C since 2017-01-01) + 32.184 s (TT − TAI).
  for (const char* text : {"2023-01-01T00:00:00Z", "2023-08-21T12:00:00Z",
                           "2023-12-31T23:59:59.5Z", "2023-08-21T12:00:00+00:00"}) {
    EXPECT_NEAR(TtMinusUtcS(ParseUtc(text)), 69.184, 1e-6) << text;
  }
}

TEST(TimeScales, TheLeapSecondAtTheEndOf2016) {
  // (Not on 2016-12-31 itself: ERFA's UTC Julian date stretches that day over 86401 s.)
  EXPECT_NEAR(TtMinusUtcS(ParseUtc("2016-12-30T12:00:00Z")), 68.184, 1e-6);
  EXPECT_NEAR(TtMinusUtcS(ParseUtc("2017-01-01T12:00:00Z")), 69.184, 1e-6);
  // 23:59:60 exists on that day only: one second after 23:59:59, one before 00:00:00.
  const Instant leap = ParseUtc("2016-12-31T23:59:60Z");
  const Instant next = ParseUtc("2017-01-01T00:00:00Z");
  EXPECT_NEAR(((next.tt_jd1 - leap.tt_jd1) + (next.tt_jd2 - leap.tt_jd2)) * kDay, 1.0, 1e-6);
  EXPECT_THROW(ParseUtc("2017-12-31T23:59:60Z"), ParameterError);
}

TEST(TimeScales, TheJ2000EpochIsTtJulianDate2451545) {
  const Instant t = ParseUtc("2000-01-01T11:58:55.816Z");
  EXPECT_NEAR(((t.tt_jd1 - 2451545.0) + t.tt_jd2) * kDay, 0.0, 1e-6);
}

TEST(TimeScales, TdbMinusTtFollowsTheAlmanacsTwoTermFormula) {
  // Astronomical Almanac: TDB − TT = 0.001657 sin g + 0.000014 sin 2g [s], g the Earth's mean
  // anomaly; the neglected terms (Jupiter's, the Moon's) stay below ~30 µs.
  double largest_s = 0.0;
  for (int month = 1; month <= 12; ++month) {
    const std::string text = "2023-" + std::string(month < 10 ? "0" : "") +
                             std::to_string(month) + "-05T00:00:00Z";
    const Instant t = ParseUtc(text);
    const double n = (t.tt_jd1 - 2451545.0) + t.tt_jd2;
    const double g = DegToRad(357.53 + 0.98560028 * n);
    const double expected_s = 0.001657 * std::sin(g) + 0.000014 * std::sin(2 * g);
    const double measured_s = TdbMinusTtS(t);
    EXPECT_NEAR(measured_s, expected_s, 5e-5) << text;
    EXPECT_LE(std::abs(measured_s), 1.7e-3) << text;
    largest_s = std::max(largest_s, std::abs(measured_s));
  }
  EXPECT_GT(largest_s, 1.4e-3);  // the annual term is there
}

TEST(TimeScales, AddSecondsAdvancesEveryScale) {
  const Instant t = ParseUtc("2023-08-21T12:00:00Z");
  const Instant later = AddSeconds(t, 1.5 * kDay);
  const Instant same = ParseUtc("2023-08-23T00:00:00Z");
  EXPECT_NEAR(((later.utc_jd1 - same.utc_jd1) + (later.utc_jd2 - same.utc_jd2)) * kDay, 0, 1e-6);
  EXPECT_NEAR(((later.tt_jd1 - same.tt_jd1) + (later.tt_jd2 - same.tt_jd2)) * kDay, 0, 1e-6);
  EXPECT_NEAR(((later.tdb_jd1 - same.tdb_jd1) + (later.tdb_jd2 - same.tdb_jd2)) * kDay, 0,
              1e-6);  // TDB − TT itself changes by ~40 µs in 1.5 d
  const Instant back = AddSeconds(later, -1.5 * kDay);
  EXPECT_NEAR(((back.tt_jd1 - t.tt_jd1) + (back.tt_jd2 - t.tt_jd2)) * kDay, 0.0, 1e-6);
  EXPECT_GE(later.tt_jd2, 0.0);
  EXPECT_LT(later.tt_jd2, 1.0);
}

// The error names the key, quotes the text and gives the allowed form.
void ExpectRejected(const std::string& text, const std::string& why) {
  try {
    ParseUtc(text, "orbit.epoch_utc");
    ADD_FAILURE() << text << " was accepted";
  } catch (const ParameterError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.field(), "orbit.epoch_utc");
    EXPECT_NE(message.find("\"" + text + "\""), std::string::npos) << message;
    EXPECT_NE(message.find("YYYY-MM-DDThh:mm:ss[.fff]Z"), std::string::npos) << message;
    EXPECT_NE(message.find(why), std::string::npos) << message;
  }
}

TEST(TimeScales, RejectsWhatIsNotStrictIso8601Utc) {
  ExpectRejected("2023-13-01T00:00:00Z", "month");
  ExpectRejected("2023-02-29T00:00:00Z", "day");
  ExpectRejected("2023-08-21T24:00:00Z", "hour");
  ExpectRejected("2023-08-21T12:60:00Z", "minute");
  ExpectRejected("2023-08-21T12:00:00", "Z or +00:00");
  ExpectRejected("2023-08-21T12:00:00+03:00", "Z or +00:00");
  ExpectRejected("2023-08-21T12:00:00Z ", "Z or +00:00");
  ExpectRejected("1800-01-01T00:00:00Z", "1900..2100");
  ExpectRejected("2101-01-01T00:00:00Z", "1900..2100");
  ExpectRejected("2023-8-21T12:00:00Z", "YYYY-MM-DDThh:mm:ss");
  ExpectRejected("2023-08-21 12:00:00Z", "YYYY-MM-DDThh:mm:ss");
  ExpectRejected("2023-08-21T12:00:00.Z", "fraction");
  ExpectRejected("", "YYYY-MM-DDThh:mm:ss");
  EXPECT_NO_THROW(ParseUtc("2023-08-21T12:00:00.123456789Z"));
  EXPECT_NO_THROW(ParseUtc("1900-01-01T00:00:00Z"));
  EXPECT_NO_THROW(ParseUtc("2100-12-31T23:59:59Z"));
}

}  // namespace
}  // namespace heliotrope::environment

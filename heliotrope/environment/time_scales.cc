#include "heliotrope/environment/time_scales.h"

#include <erfa.h>

#include <charconv>
#include <cmath>
#include <string>

#include "heliotrope/core/parameter_error.h"

namespace heliotrope::environment {
namespace {

constexpr double kSecondsPerDay = 86400.0;
constexpr int kFirstYear = 1900;
constexpr int kLastYear = 2100;

[[noreturn]] void Reject(std::string_view what, std::string_view text, std::string_view why) {
  throw ParameterError(std::string(what), "\"" + std::string(text) + "\"",
                       std::string(why) +
                           "; the form is ISO 8601 UTC, YYYY-MM-DDThh:mm:ss[.fff]Z (or "
                           "+00:00 for the Z), years 1900..2100");
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

/// The fields of "YYYY-MM-DDThh:mm:ss[.f...]" followed by "Z" or "+00:00", nothing else.
struct Fields {
  int year = 0, month = 0, day = 0, hour = 0, minute = 0;
  double second = 0.0;
};

int Number(std::string_view text, std::size_t at, std::size_t digits) {
  int value = 0;
  for (std::size_t i = at; i < at + digits; ++i) value = value * 10 + (text[i] - '0');
  return value;
}

/// Empty on success, else why `text` does not have the form.
std::string_view ReadFields(std::string_view text, Fields& fields) {
  constexpr std::string_view kPattern = "dddd-dd-ddTdd:dd:dd";
  if (text.size() < kPattern.size()) return "it does not read YYYY-MM-DDThh:mm:ss";
  for (std::size_t i = 0; i < kPattern.size(); ++i) {
    const bool ok = kPattern[i] == 'd' ? IsDigit(text[i]) : text[i] == kPattern[i];
    if (!ok) return "it does not read YYYY-MM-DDThh:mm:ss";
  }
  std::size_t end = kPattern.size();
  if (text[end] == '.') {
    std::size_t digits = 0;
    while (end + 1 + digits < text.size() && IsDigit(text[end + 1 + digits])) ++digits;
    if (digits == 0 || digits > 9) return "the fraction of a second needs 1 to 9 digits";
    end += 1 + digits;
  }
  const std::string_view zone = text.substr(end);
  if (zone != "Z" && zone != "+00:00") return "it must end in Z or +00:00 (UTC)";
  fields.year = Number(text, 0, 4);
  fields.month = Number(text, 5, 2);
  fields.day = Number(text, 8, 2);
  fields.hour = Number(text, 11, 2);
  fields.minute = Number(text, 14, 2);
  const char* first = text.data() + 17;
  std::from_chars(first, text.data() + end, fields.second);  // digits checked above
  return {};
}

std::string_view DateError(int status) {
  switch (status) {
    case -2: return "the month is not 01..12";
    case -3: return "the day does not exist in that month";
    case -4: return "the hour is not 00..23";
    case -5: return "the minute is not 00..59";
    case 2: case 3: return "the second is beyond the end of that day (60 only on a leap second)";
    default: return "the date is not valid";  // -1 (the year) and -6 are caught earlier
  }
}

void Normalize(double& jd1, double& jd2) {
  const double whole = std::floor(jd2);
  jd1 += whole;
  jd2 -= whole;
}

/// TDB from TT by eraDtdb at the geocentre (elong = u = v = 0), where the UT argument (the
/// fraction of the day; UTC's for UT1's) only enters the topocentric terms, which vanish.
void SetTdb(Instant& t) {
  const double tdb_minus_tt_s = eraDtdb(t.tt_jd1, t.tt_jd2, t.utc_jd2, 0.0, 0.0, 0.0);
  t.tdb_jd1 = t.tt_jd1;
  t.tdb_jd2 = t.tt_jd2 + tdb_minus_tt_s / kSecondsPerDay;
}

}  // namespace

Instant ParseUtc(std::string_view text, std::string_view what) {
  Instant t = ParseUtcOnly(text, what);
  double tai1 = 0.0, tai2 = 0.0;
  if (eraUtctai(t.utc_jd1, t.utc_jd2, &tai1, &tai2) < 0) Reject(what, text, "ERFA rejects it");
  eraTaitt(tai1, tai2, &t.tt_jd1, &t.tt_jd2);
  SetTdb(t);
  return t;
}

Instant ParseUtcOnly(std::string_view text, std::string_view what) {
  Fields f;
  if (const std::string_view why = ReadFields(text, f); !why.empty()) Reject(what, text, why);
  if (f.year < kFirstYear || f.year > kLastYear) Reject(what, text, "the year is not 1900..2100");
  if (!(f.second < 61.0)) Reject(what, text, "the second is not 00..60");
  Instant t;
  // Status +1 is "dubious year" (before 1960 or past ERFA's leap-second table): accepted,
  // UTC then being taken as TAI (before 1960) or the last table entry applying.
  const int status = eraDtf2d("UTC", f.year, f.month, f.day, f.hour, f.minute, f.second,
                              &t.utc_jd1, &t.utc_jd2);
  if (status != 0 && status != 1) Reject(what, text, DateError(status));
  return t;
}

Instant AddSeconds(const Instant& t, double seconds) {
  const double days = seconds / kSecondsPerDay;
  Instant out = t;
  out.utc_jd2 += days;
  out.tt_jd2 += days;
  Normalize(out.utc_jd1, out.utc_jd2);
  Normalize(out.tt_jd1, out.tt_jd2);
  SetTdb(out);  // TDB − TT drifts by up to 0.3 ns/s: recomputed, not advanced
  return out;
}

}  // namespace heliotrope::environment

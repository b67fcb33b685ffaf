#pragma once
/// Time scales (docs/environment.md), by ERFA (the IAU SOFA routines): UTC as ISO 8601 text to
/// two-part Julian dates in UTC, TT and TDB. Two-part dates keep the precision of a double
/// for each part (jd1 the day, jd2 the fraction, as ERFA's routines take them).

#include <string_view>

namespace heliotrope::environment {

/// One instant in three scales, each a two-part Julian date [d]: jd = jd1 + jd2.
struct Instant {
  double utc_jd1 = 0.0, utc_jd2 = 0.0;
  double tt_jd1 = 0.0, tt_jd2 = 0.0;
  double tdb_jd1 = 0.0, tdb_jd2 = 0.0;
};

/// The instant of "YYYY-MM-DDThh:mm:ss[.fff]Z" (the trailing Z, or "+00:00", required: UTC),
/// years 1900..2100. UTC → TAI by ERFA's leap-second table, TAI → TT (+32.184 s), TT → TDB
/// by eraDtdb at the geocentre. Throws ParameterError naming `what` (the key, e.g.
/// "orbit.epoch_utc"), the text and the allowed form.
Instant ParseUtc(std::string_view text, std::string_view what = "utc");

/// The same checks, and UTC alone (utc_jd1, utc_jd2; the other scales left 0): what a
/// validator needs, without the cost of TDB's series (eraDtdb, some 10^4 instructions).
Instant ParseUtcOnly(std::string_view text, std::string_view what = "utc");

/// The instant `seconds` after `t`: TT advances by `seconds`, TDB follows from the new TT
/// (eraDtdb); UTC advances by the same seconds, ignoring a leap second inside the interval
/// (docs/environment.md). Two-part dates stay normalised (jd2 in [0, 1)).
Instant AddSeconds(const Instant& t, double seconds);

}  // namespace heliotrope::environment

#pragma once
/// The one JSON writer of the command line's outputs (simulate, recover and currents --json,
/// a campaign's summary.json, a report's manifest.json). A document is built as an
/// nlohmann::ordered_json, whose objects keep their keys in the order they were added, and
/// written by WriteJson in the format those files have always had.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace heliotrope::io {

using Json = nlohmann::ordered_json;

/// `value` on one line without spaces, keys in insertion order. A double is written as
/// JsonNumber writes it (shortest round-trip form: 60 as "60" where nlohmann's dump writes
/// "60.0"; NaN and infinity as null) and a string as JsonString escapes it (bytes that are
/// not UTF-8 pass through, where nlohmann's dump would throw).
std::string WriteJson(const Json& value);

/// The value, or null when there is none.
template <typename T>
Json ValueOrNull(const std::optional<T>& value) {
  return value ? Json(*value) : Json(nullptr);
}

}  // namespace heliotrope::io

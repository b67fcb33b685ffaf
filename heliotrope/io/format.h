#pragma once
/// Text formats shared by the CLI's writers and readers: numbers in shortest round-trip
/// form (what fmt's "{}" gives), JSON strings, and comma-separated number lists.

#include <charconv>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace heliotrope::io {

/// A double in the shortest form that reads back to the same value ("0.1", "1e-300");
/// "null" for NaN or infinity, which JSON cannot hold.
std::string JsonNumber(double value);

/// A JSON string literal, quoted and escaped.
std::string JsonString(std::string_view text);

/// `text` on one line, whatever it holds: each line break written as "\n" or "\r". For error
/// messages, which quote file names, keys and values.
std::string OneLine(std::string_view text);

/// How much of a value error messages echo.
inline constexpr std::size_t kEchoBytes = 80;

/// `text` as an error message echoes what the user gave, which may be megabytes: whole when
/// at most `max_bytes` long, otherwise its first `max_bytes` (cut before a UTF-8 character,
/// never inside one) followed by "… (N bytes)", N the whole length.
std::string Shorten(std::string_view text, std::size_t max_bytes = kEchoBytes);

/// Reads `text` as one number of type T: true when the whole text is that number as
/// std::from_chars reads it (no spaces, no '+'; "nan" and "inf" for a floating-point T).
template <typename T>
bool ParseNumber(std::string_view text, T* value) {
  if (text.empty()) return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

/// Parses "a,b,c" into numbers (spaces around items allowed; "nan" and "inf" accepted, so
/// that bad readings can be passed on and judged). Returns nothing when an item is not a
/// number or the count is not `count`.
std::optional<std::vector<double>> ParseNumberList(std::string_view text, std::size_t count);

}  // namespace heliotrope::io

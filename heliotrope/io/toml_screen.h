#pragma once
/// The screening pass of the configuration reader: one pass over a TOML text before toml++
/// sees it, refusing what the parser must never be given (keys of too many parts, nesting
/// too deep, numbers no double or 64-bit integer holds).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace heliotrope::io {

struct TextProblem {
  int line = 0;      ///< 1-based line of the text
  std::string key;   ///< the key the problem is in, as written ("" for a limit)
  std::string what;  ///< "... is not allowed: ..."
};

/// "WHAT is BYTES bytes; a configuration may have at most ... (4 MiB)".
std::string TooBig(std::string_view what, std::size_t bytes);

/// The first problem of the TOML text, if any: a key or table name of more than
/// kMaxKeyParts dotted parts, arrays and inline tables nested more than kMaxNesting deep, or
/// a number out of range. Comments and TOML's four kinds of string do not count.
std::optional<TextProblem> ScreenToml(std::string_view text);

}  // namespace heliotrope::io

#include "heliotrope/io/toml_screen.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <limits>

#include "heliotrope/io/config.h"
#include "heliotrope/io/format.h"

namespace heliotrope::io {
namespace {

// ---- What the parser is never given ------------------------------------------------------
// One pass over the text, before toml++ sees it: keys of more than kMaxKeyParts parts and
// arrays or inline tables nested more than kMaxNesting deep are refused (toml++ recurses on
// them: a key of 50,000 parts ran off the end of the stack), and so are numbers that no
// double or 64-bit integer holds (toml++ says only "could not be interpreted"). The pass
// knows TOML's comments and its four kinds of string, whose dots and brackets do not count.

// Where the string opening at `i` ends (one past its closing quote, or its line's end for a
// one-line string left open: TOML ends it there too); counts the lines it spans.
std::size_t SkipString(std::string_view t, std::size_t i, int* line) {
  const char quote = t[i];
  const bool basic = quote == '"';
  if (t.substr(i, 3) == std::string_view(basic ? R"(""")" : "'''")) {
    for (i += 3; i < t.size(); ++i) {
      if (basic && t[i] == '\\') {
        if (i + 1 < t.size() && t[i + 1] == '\n') ++*line;
        ++i;
      } else if (t[i] == '\n') {
        ++*line;
      } else if (t[i] == quote && t.substr(i, 3) == std::string_view(basic ? R"(""")" : "'''")) {
        // The closing delimiter is the last three quotes of the run ("""a"""" is 'a"').
        while (i < t.size() && t[i] == quote) ++i;
        return i;
      }
    }
    return t.size();
  }
  for (++i; i < t.size() && t[i] != '\n'; ++i) {
    if (t[i] == quote) return i + 1;
    if (basic && t[i] == '\\' && i + 1 < t.size() && t[i + 1] != '\n') ++i;
  }
  return i;
}

// Why the value token `token` (a number as TOML writes it, or anything else) cannot be
// read, or "" when it can or is not a number.
std::string OutOfRange(std::string_view token) {
  std::string s;
  for (char c : token) {
    if (c != '_') s += c;
  }
  if (!s.empty() && s.front() == '+') s.erase(s.begin());
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  const std::size_t sign = !s.empty() && s.front() == '-' ? 1 : 0;
  if (s.size() > sign && s.find_first_not_of("0123456789", sign) == std::string::npos) {
    std::int64_t integer = 0;
    if (std::from_chars(begin, end, integer).ec != std::errc::result_out_of_range) return "";
    return fmt::format(
        "{} is not allowed: out of range; integers are {}..{} (write a larger number as a "
        "float, 1e20)",
        Shorten(token), std::numeric_limits<std::int64_t>::min(),
        std::numeric_limits<std::int64_t>::max());
  }
  double number = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, number);
  if (ptr != end || ec != std::errc::result_out_of_range) return "";
  // Out of range is too large or too small (which TOML reads as 0): the decimal exponent of
  // the leading digit tells which.
  const std::size_t e = std::min(s.find_first_of("eE"), s.size());
  const std::string_view mantissa = std::string_view(s).substr(sign, e - sign);
  const std::size_t point = std::min(mantissa.find('.'), mantissa.size());
  const std::size_t first = mantissa.find_first_of("123456789");
  if (first == std::string_view::npos) return "";
  long order = first < point ? static_cast<long>(point - first) : -static_cast<long>(first - point);
  if (e < s.size()) {
    std::string_view exponent = std::string_view(s).substr(e + 1);
    if (!exponent.empty() && exponent.front() == '+') exponent.remove_prefix(1);
    constexpr long kHuge = 1L << 40;  // beyond any double's exponent, far from overflow
    long value = 0;
    if (std::from_chars(exponent.data(), exponent.data() + exponent.size(), value).ec ==
        std::errc::result_out_of_range) {
      value = exponent.front() == '-' ? -kHuge : kHuge;
    }
    order += std::clamp(value, -kHuge, kHuge);
  }
  if (order <= 0) return "";
  return fmt::format("{} is not allowed: out of range; a number is at most {} in magnitude",
                     Shorten(token), std::numeric_limits<double>::max());
}

// The pass's state, one character (or token) at a time.
class Screener {
 public:
  explicit Screener(std::string_view text) : t_(text) {}

  std::optional<TextProblem> Run() {
    while (i_ < t_.size()) {
      if (auto problem = Step(t_[i_])) return problem;
    }
    return std::nullopt;
  }

 private:
  std::optional<TextProblem> Step(char c) {
    if (SkipBlank(c)) return std::nullopt;
    if (!in_key_ && depth_ == 0 && line_start_ && c == '[') {  // [table] or [[array of tables]]
      i_ += t_.substr(i_, 2) == "[[" ? 2 : 1;
      in_key_ = in_header_ = true;
      parts_ = 1;
      key_begin_ = i_;
      line_start_ = false;
      return std::nullopt;
    }
    const bool key_char = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                          c == '"' || c == '\'';
    if (!in_key_ && key_char && ((depth_ == 0 && line_start_) || (depth_ > 0 && expect_key_))) {
      in_key_ = true;  // a key starts here: bare, quoted or dotted
      parts_ = 1;
      key_begin_ = i_;
    }
    line_start_ = expect_key_ = false;
    if (c == '"' || c == '\'') {
      i_ = SkipString(t_, i_, &line_);
      return std::nullopt;
    }
    if (in_key_) return KeyChar(c);
    if (std::string_view("[{]},").find(c) != std::string_view::npos) return Structure(c);
    // A value: a number, boolean, date or time (or a mistake), up to its delimiter.
    const std::size_t end = std::min(t_.find_first_of(" \t\r\n,[]{}#=\"'", i_), t_.size());
    if (std::string why = OutOfRange(t_.substr(i_, end - i_)); !why.empty()) {
      return TextProblem{line_, Name(), why};
    }
    i_ = std::max(end, i_ + 1);
    return std::nullopt;
  }

  // Line breaks, blanks and comments; true when `c` was one.
  bool SkipBlank(char c) {
    if (c == '\n') {
      ++line_;
      ++i_;
      if (depth_ == 0) {
        line_start_ = true;
        in_key_ = in_header_ = false;
      }
      return true;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i_;
      return true;
    }
    if (c == '#') {
      while (i_ < t_.size() && t_[i_] != '\n') ++i_;
      return true;
    }
    return false;
  }

  // A character of a key or table name (outside its quoted parts).
  std::optional<TextProblem> KeyChar(char c) {
    if (c == '.' && ++parts_ > kMaxKeyParts) {
      return TextProblem{line_, "",
                         fmt::format("a key or table name of more than {} dotted parts is not "
                                     "allowed: at most {} (the configuration's keys have two: "
                                     "table.key)",
                                     kMaxKeyParts, kMaxKeyParts)};
    }
    if ((c == '=' && !in_header_) || (c == ']' && in_header_)) {
      if (in_header_) {
        table_ = Trimmed(key_begin_, i_);
        key_.clear();
        i_ += t_.substr(i_, 2) == "]]" ? 2 : 1;
      } else {
        if (depth_ == 0) key_ = Trimmed(key_begin_, i_);
        ++i_;
      }
      in_key_ = in_header_ = false;
      return std::nullopt;
    }
    ++i_;
    return std::nullopt;
  }

  // An array's or inline table's bracket, or a comma between items.
  std::optional<TextProblem> Structure(char c) {
    ++i_;
    if (c == '[' || c == '{') {
      if (depth_ == kMaxNesting) {
        return TextProblem{line_, "",
                           fmt::format("arrays and inline tables nested more than {} deep are "
                                       "not allowed: at most {} (the configuration's deepest, "
                                       "thrusters.custom, is two deep)",
                                       kMaxNesting, kMaxNesting)};
      }
      brackets_[static_cast<std::size_t>(depth_++)] = c;
      expect_key_ = c == '{';
    } else if (c == ']' || c == '}') {
      depth_ = std::max(depth_ - 1, 0);
    } else {
      expect_key_ = depth_ > 0 && brackets_[static_cast<std::size_t>(depth_ - 1)] == '{';
    }
    return std::nullopt;
  }

  std::string Name() const { return table_.empty() || key_.empty() ? key_ : table_ + "." + key_; }

  std::string Trimmed(std::size_t begin, std::size_t end) const {
    std::string_view s = t_.substr(begin, end - begin);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return Shorten(s);
  }

  std::string_view t_;
  std::size_t i_ = 0;
  int line_ = 1;
  std::array<char, kMaxNesting> brackets_{};  // the open arrays '[' and inline tables '{'
  int depth_ = 0;
  bool line_start_ = true;   // nothing but blanks yet on this line
  bool expect_key_ = false;  // just after an inline table's '{' or ','
  bool in_key_ = false, in_header_ = false;
  int parts_ = 0;
  std::size_t key_begin_ = 0;
  std::string table_, key_;  // the last [table] and top-level key, as written
};

}  // namespace

std::string TooBig(std::string_view what, std::size_t bytes) {
  return fmt::format("{} is {} bytes; a configuration may have at most {} bytes (4 MiB)", what,
                     bytes, kMaxConfigBytes);
}

std::optional<TextProblem> ScreenToml(std::string_view text) { return Screener(text).Run(); }

}  // namespace heliotrope::io

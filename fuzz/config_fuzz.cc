// libFuzzer target: the configuration parser on arbitrary text.
//
// Input: a TOML document (what --config would read), optionally followed by a NUL byte and
// --set arguments, one per line. A run written "\x01N\x01TEXT\x01" stands for TEXT written N
// times (N up to 999999, the input growing to at most 1 MiB), so that a few bytes of corpus
// can hold the shapes a hostile user writes with a script: a key of 50,000 dotted parts,
// arrays or inline tables nested 100,000 deep, in a file or in a --set value.
//
// Properties: ParseConfig either returns a configuration whose scenario, sensor and
// dispersion pass the library's own validation (so every value it lets through can run),
// or throws ConfigError with a non-empty one-line message of at most 2,000 bytes (values it
// echoes are cut); it throws nothing else, and never crashes (ASan + UBSan), however deep the
// input is nested.

#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/fuzz_check.h"
#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/io/config.h"

namespace {

constexpr std::size_t kMaxExpandedBytes = std::size_t{1} << 20;

// The input with every "\x01N\x01TEXT\x01" written out; a \x01 that starts no such run stays.
std::string Expand(std::string_view input) {
  std::string out;
  while (!input.empty()) {
    const std::size_t start = input.find('\x01');
    out += input.substr(0, start);
    if (start == std::string_view::npos) break;
    input.remove_prefix(start + 1);
    std::size_t count = 0, digits = 0;
    while (digits < input.size() && digits < 6 && input[digits] >= '0' && input[digits] <= '9') {
      count = count * 10 + static_cast<std::size_t>(input[digits++] - '0');
    }
    if (digits == 0 || digits >= input.size() || input[digits] != '\x01') {
      out += '\x01';
      continue;
    }
    input.remove_prefix(digits + 1);
    const std::size_t end = input.find('\x01');
    const std::string_view text = input.substr(0, end);
    for (std::size_t n = 0; n < count && out.size() + text.size() <= kMaxExpandedBytes; ++n) {
      out += text;
    }
    input.remove_prefix(end == std::string_view::npos ? input.size() : end + 1);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string expanded = Expand(std::string_view(reinterpret_cast<const char*>(data), size));
  const std::string_view input = expanded;
  const std::size_t nul = input.find('\0');
  const std::string_view document = input.substr(0, nul);
  std::vector<std::string> sets;
  if (nul != std::string_view::npos) {
    std::string_view rest = input.substr(nul + 1);
    while (!rest.empty()) {
      const std::size_t end = rest.find('\n');
      sets.emplace_back(rest.substr(0, end));
      if (end == std::string_view::npos) break;
      rest.remove_prefix(end + 1);
    }
  }
  try {
    const heliotrope::io::Config config = heliotrope::io::ParseConfig(document, "fuzz.toml", sets);
    try {
      heliotrope::sim::ValidateScenario(config.scenario);
      heliotrope::campaign::ValidateDispersion(config.dispersion);
    } catch (const std::exception& error) {
      FUZZ_CHECK(false, "a loaded configuration fails validation: %s", error.what());
    }
    FUZZ_CHECK(config.cases >= 1, "campaign.cases = %ld", config.cases);
  } catch (const heliotrope::io::ConfigError& error) {
    const std::string_view message = error.what();
    FUZZ_CHECK(!message.empty(), "an empty error message");
    FUZZ_CHECK(message.find('\n') == std::string_view::npos &&
                   message.find('\r') == std::string_view::npos,
               "the error is not one line: %s", error.what());
    FUZZ_CHECK(message.size() <= 2000, "an error of %zu bytes: %.300s...", message.size(),
               error.what());
  }
  return 0;
}

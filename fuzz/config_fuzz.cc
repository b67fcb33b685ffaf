// libFuzzer target: the configuration parser on arbitrary text.
//
// Input: a TOML document (what --config would read), optionally followed by a NUL byte and
// --set arguments, one per line.
//
// Properties: ParseConfig either returns a configuration whose scenario, sensor and
// dispersion pass the library's own validation (so every value it lets through can run),
// or throws ConfigError with a non-empty one-line message; it throws nothing else, and
// never crashes (ASan + UBSan).

#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/fuzz_check.h"
#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/io/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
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
  }
  return 0;
}

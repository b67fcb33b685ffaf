// Flies heliotrope's test turn (the paper's Figs. 9-11; docs/specification.md §4-5) through
// the installed library and prints its outcome as one JSON object: the same figures as
// `heliotrope simulate --json`.
//
// The scenario is the default configuration's (what `heliotrope config` prints, and what
// `heliotrope simulate` flies without --config or --set): the Sun first seen at α = 85°,
// φ = 30°, the default estimator and controller. To change it, pass settings as the CLI's
// --set does, e.g. {"estimator.name=paper"}.

#include <charconv>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include "heliotrope/io/config.h"
#include "heliotrope/sim/simulation.h"

namespace {

// The shortest text that reads back as the same double (JSON has no NaN or infinity).
std::string JsonNumber(double value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

}  // namespace

int main() {
  try {
    const heliotrope::io::Config config =
        heliotrope::io::ParseConfig(std::nullopt, "the default configuration", {});
    heliotrope::sim::ValidateScenario(config.scenario);  // throws ParameterError, naming the key
    const heliotrope::sim::RunResult result = heliotrope::sim::RunSimulation(config.scenario);
    std::printf("{\"success\":%s,\"acquisition_time_s\":%s,\"fuel_kg\":%s,\"pulses\":%ld}\n",
                result.success ? "true" : "false",
                result.acquisition_time_s ? JsonNumber(*result.acquisition_time_s).c_str() : "null",
                JsonNumber(result.fuel_kg).c_str(), result.pulses);
    return result.success ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "embed: %s\n", error.what());
    return 2;
  }
}

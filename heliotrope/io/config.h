#pragma once
/// The configuration: an embedded default TOML document (what `heliotrope config` prints),
/// overlaid by a file (--config) and then by `key=value` settings (--set), in that order.
///
/// The keys, their units, ranges, documentation and defaults are the parameter table of
/// heliotrope/sim/parameters.cc (sim::Parameters()); the default document is generated from
/// it and is the schema: a key it does not have is unknown, and a value must have the type of
/// the default (an integer is accepted where a number is expected). Every
/// error names where the value came from (file and line, or the --set argument), the key,
/// the value and what is allowed.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sim/parameters.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::io {

class ConfigError : public std::runtime_error {
 public:
  /// The message through io::OneLine (a --set argument may hold a line break): errors are
  /// one line.
  explicit ConfigError(const std::string& message);
};

/// One key's final value, as TOML text, and where it came from ("default", "FILE:LINE",
/// "--set 'key=value'").
struct ResolvedKey {
  std::string key;
  std::string value;
  std::string origin;
};

/// The most cases a campaign may have (campaign.cases, campaign --cases).
inline constexpr long kMaxCases = sim::kMaxCases;

/// Seeds are 0..kMaxSeed (sim.seed, campaign.seed, --seed): TOML's integers are 64-bit signed.
inline constexpr std::int64_t kMaxSeed = sim::kMaxSeed;

/// What is read of a configuration, far beyond any real one (the default document is 8 KB,
/// its keys have two parts, table.key, and its deepest array, thrusters.custom, is two deep):
/// the text is checked against these before the TOML parser sees it, whose recursion a
/// hostile document could otherwise drive past the end of the stack.
inline constexpr std::size_t kMaxConfigBytes = std::size_t{4} << 20;  ///< a file or --set value
inline constexpr int kMaxKeyParts = 16;  ///< dotted parts of one key or table name
inline constexpr int kMaxNesting = 16;   ///< arrays and inline tables inside one another

struct Config {
  sensor::PyramidSensorParams sensor;     ///< [sensor] table, converted to radians
  std::string estimator_name;             ///< estimator.name
  sim::Scenario scenario;                 ///< everything `simulate` needs, validated
  campaign::DispersionParams dispersion;  ///< [dispersion]
  long cases = 10000;                     ///< campaign.cases
  std::uint64_t campaign_seed = 1;        ///< campaign.seed
  std::vector<std::string> warnings;      ///< advice that is not an error (e.g. small ε_PR)
  std::vector<ResolvedKey> resolved;      ///< every key, in document order
};

/// The default configuration document, generated from sim::Parameters() (sim::DefaultDocument):
/// every key commented with its unit and range.
std::string_view DefaultConfigToml();

/// Loads the default, then `path` (if given), then each `sets` entry ("key=value", the value
/// written as in TOML; one that is not valid TOML is a string if it is a bare word, i.e. does
/// not start like a number, array, inline table or quoted string). `path` must be a regular
/// file (not a device, FIFO, socket or folder) of at most kMaxConfigBytes; the file and each
/// value must keep to kMaxKeyParts and kMaxNesting, and numbers must fit a double or a 64-bit
/// integer. Throws ConfigError with a one-line message; values it echoes are cut by
/// io::Shorten.
Config LoadConfig(const std::optional<std::string>& path, const std::vector<std::string>& sets);

/// LoadConfig for a document already read: `text` (none: the default alone) named `source`
/// in messages, then `sets`. Throws ConfigError with a one-line message, and nothing else.
Config ParseConfig(const std::optional<std::string_view>& text, std::string_view source,
                   const std::vector<std::string>& sets);

}  // namespace heliotrope::io

// `heliotrope config`: print the default configuration; with --config or --set, check them
// and print every key's value and where it came from.

#include <fmt/format.h>

#include "apps/heliotrope/common.h"
#include "heliotrope/io/config.h"

namespace heliotrope::cli {

void AddConfigCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "config",
      "Print the default configuration (TOML, commented with units); with --config/--set, "
      "check them and print each key's value and origin");
  auto options = std::make_shared<ConfigOptions>();
  AddConfigOptions(*command, *options);
  command->callback([options] {
    if (!options->config_path && options->sets.empty()) {
      fmt::print("{}", io::DefaultConfigToml());
      return;
    }
    const io::Config config = Load(*options);
    for (const io::ResolvedKey& key : config.resolved) {
      fmt::print("{} = {}  # {}\n", key.key, key.value, key.origin);
    }
  });
}

}  // namespace heliotrope::cli

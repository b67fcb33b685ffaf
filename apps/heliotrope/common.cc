#include "apps/heliotrope/common.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/format.h"

namespace heliotrope::cli {

void AddConfigOptions(CLI::App& command, ConfigOptions& options) {
  command.add_option("--config", options.config_path,
                     "TOML configuration file (see `heliotrope config` for every key)");
  command
      .add_option("--set", options.sets,
                  "Override one key, written as in TOML: --set sensor.beta_deg=60 "
                  "(repeatable, applied after --config)")
      ->allow_extra_args(false);
}

void AddEstimatorOption(CLI::App& command, ConfigOptions& options) {
  command
      .add_option("--estimator", options.estimator,
                  "Sun-direction estimator, the config key estimator.name (default tracking): "
                  "paper, model, wls, "
                  "tracking")
      ->check(EstimatorValidator());
}

CLI::Validator EstimatorValidator() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        try {
          estimation::ValidateEstimatorName(name);
        } catch (const ParameterError& error) {
          return fmt::format("'{}' is not allowed: {}", io::Shorten(name), error.allowed());
        }
        return "";
      },
      "NAME");
}

CLI::Validator IntegerIn(std::int64_t lo, std::int64_t hi, const std::string& note) {
  return CLI::Validator(
      [lo, hi, note](std::string& text) -> std::string {
        std::int64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        const std::size_t digits = !text.empty() && text.front() == '-' ? 1 : 0;
        const bool decimal = ptr == end && ec == std::errc() && text.size() > digits &&
                             (text[digits] != '0' || text.size() == 1);
        if (decimal && value >= lo && value <= hi) return "";
        return fmt::format(
            "'{}' is not allowed: an integer {}..{} in decimal digits, without a "
            "leading zero{}",
            io::Shorten(text), lo, hi, note.empty() ? "" : " " + note);
      },
      fmt::format("{}..{}", lo, hi));
}

io::Config Load(const ConfigOptions& options) {
  io::Config config;
  std::vector<std::string> sets = options.sets;
  if (options.estimator) sets.push_back("estimator.name=" + *options.estimator);
  try {
    config = io::LoadConfig(options.config_path, sets);
  } catch (const io::ConfigError& error) {
    throw UsageError(error.what());
  }
  for (const std::string& warning : config.warnings) {
    fmt::print(stderr, "heliotrope: warning: {}\n", warning);
  }
  return config;
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path temporary = fs::path(path + ".partial");
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw UsageError(
          fmt::format("cannot write '{}': the folder does not exist or is not writable", path));
    }
    out << text;
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw UsageError(fmt::format("cannot write '{}': the write failed (disk full?)", path));
    }
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw UsageError(fmt::format("cannot write '{}': {}", path, error.message()));
  }
}

void AddThreadsOption(CLI::App& command, int& threads) {
  command.add_option("--threads", threads, "Worker threads (default: all cores)")
      ->check(IntegerIn(1, kMaxThreads));
}

void EnsureFolder(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error)
    throw UsageError(fmt::format("--out {}: cannot create the folder: {}", path, error.message()));
}

void CheckOutputFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(path, error)) {
    throw UsageError(
        fmt::format("--out {}: is a folder; a file path in an existing folder is needed", path));
  }
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, error)) {
    throw UsageError(fmt::format(
        "--out {}: cannot write: {} is not an existing folder; a file path in an existing "
        "folder is needed",
        path, parent.string()));
  }
}

void CheckCases(long cases) {
  if (cases < 1 || cases > io::kMaxCases) {
    throw UsageError(
        fmt::format("--cases {} is not allowed: an integer 1..{}", cases, io::kMaxCases));
  }
}

int DefaultThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

}  // namespace heliotrope::cli

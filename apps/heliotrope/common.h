#pragma once
// What every subcommand shares: the configuration options, the error that means "exit 2",
// and writing results to a file or to stdout.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "heliotrope/io/config.h"

namespace heliotrope::cli {

/// A usage error or bad input: main prints "heliotrope: error: <what>" and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Ends the program with `code` after what was printed (e.g. 130 after an interruption).
struct ExitRequest {
  int code;
};

struct ConfigOptions {
  std::optional<std::string> config_path;
  std::vector<std::string> sets;
  std::optional<std::string> estimator;  ///< --estimator NAME: estimator.name, after the --sets
};

/// Adds --config FILE and --set key=value (repeatable) to `command`.
void AddConfigOptions(CLI::App& command, ConfigOptions& options);

/// Adds --estimator NAME (the config key estimator.name) to `command`.
void AddEstimatorOption(CLI::App& command, ConfigOptions& options);

/// The check of an --estimator option: one of the estimators' names. The error names the
/// option as typed ("--estimator: 'kalman' is not allowed: one of: ...").
CLI::Validator EstimatorValidator();

/// The check of every integer option: the whole text, as typed, is an integer lo..hi in
/// decimal digits, '-' only before a negative one; no '+', spaces, 0x, exponent or leading
/// zero ("010" is refused, neither read as octal 8 nor as 10), so that what CLI11 then reads
/// is exactly the number typed (it would read "010" as 8 and saturate 2^64 to 2^64 - 1).
/// The error quotes the text (io::Shorten) and gives the range, then `note` if any; --help
/// shows "lo..hi".
CLI::Validator IntegerIn(std::int64_t lo, std::int64_t hi, const std::string& note = "");

/// The most worker threads (--threads).
inline constexpr int kMaxThreads = 1024;

/// Loads the configuration; prints its warnings to stderr.
io::Config Load(const ConfigOptions& options);

/// Writes `text` to `path` through a temporary file renamed into place, so that a reader
/// never sees a partial file. Throws UsageError when the file cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// The hardware's thread count, at least 1.
int DefaultThreads();

/// Adds --threads N (1..kMaxThreads, default all cores) to `command`.
void AddThreadsOption(CLI::App& command, int& threads);

/// Creates the folder `path` (given as option --out) if needed; throws UsageError if it cannot.
void EnsureFolder(const std::string& path);

/// Before any work: throws UsageError unless `path` (option --out) can be a file, i.e. its
/// folder exists and it is not itself a folder.
void CheckOutputFile(const std::string& path);

/// Throws UsageError unless `cases` (option --cases) is 1..io::kMaxCases.
void CheckCases(long cases);

/// `heliotrope campaign`'s options, shared with `report`, which runs one.
struct CampaignOptions {
  ConfigOptions config;
  std::optional<long> cases;
  std::optional<std::uint64_t> seed;
  int threads = DefaultThreads();
  std::string out = "campaign";
  bool resume = false;
};

/// Runs a campaign as `heliotrope campaign` does (printing its summary table).
void RunCampaign(const CampaignOptions& options);

/// The --config/--set/--estimator arguments that a rerun command must repeat.
std::string RerunSuffix(const ConfigOptions& config);

// Each subcommand registers itself on the application.
void AddConfigCommand(CLI::App& app);
void AddCurrentsCommand(CLI::App& app);
void AddRecoverCommand(CLI::App& app);
void AddCharacteristicCommand(CLI::App& app);
void AddErrmapCommand(CLI::App& app);
void AddStudiesCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddCampaignCommand(CLI::App& app);
void AddCompareCommand(CLI::App& app);
void AddReportCommand(CLI::App& app);

}  // namespace heliotrope::cli

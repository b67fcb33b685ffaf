#pragma once
// What every subcommand shares: the configuration options, the error that means "exit 2",
// and writing results to a file or to stdout.

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "heliotrope/core/parallel.h"
#include "heliotrope/io/config.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::cli {

/// A usage error or bad input: main prints "heliotrope: error: <what>" and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Ends the program with `code` after what was printed (e.g. 130 after an interruption).
/// What the command created stays (an interrupted campaign is resumed from it) unless
/// `remove_outputs` asks main to remove it (RemoveCreatedOutputs).
struct ExitRequest {
  int code;
  bool remove_outputs = false;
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

/// The estimator that needs a history (the gyro, earlier readings): for one reading it is
/// "model" (see estimation::MakeEstimator), so the studies of single readings leave it out.
inline constexpr std::string_view kHistoryEstimator = "tracking";

/// The registry's estimators (estimation::EstimatorNames) but kHistoryEstimator, in its
/// order: those the studies of single readings (errmap, compare, report) set side by side.
std::vector<std::string> SingleReadingEstimatorNames();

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
using heliotrope::kMaxThreads;

/// Loads the configuration; prints its warnings to stderr.
io::Config Load(const ConfigOptions& options);

/// `path` as an error message shows it: on one line, and a long one cut in its middle.
std::string ShownPath(const std::string& path);

/// "cannot <what> '<path>': <the OS's reason for errno_value>", for a UsageError.
std::string FileErrorMessage(std::string_view what, const std::string& path, int errno_value);

/// A file written under a temporary name (path + ".partial") and renamed into place by
/// Commit(), so that a reader never sees a partial file; destroyed before Commit() (an error,
/// an interruption) it removes the temporary. Throws UsageError naming the path and the OS's
/// reason when the file cannot be opened or written.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  void Write(std::string_view text);
  void Commit();

 private:
  std::string path_, temporary_;
  int fd_ = -1;
};

/// A trace.csv written as a run goes, in constant memory (in pieces, through an AtomicFile):
/// Add each row, then Commit what was written (also a run that stopped early).
class TraceFile {
 public:
  explicit TraceFile(const std::string& path);
  void Add(const sim::TraceRow& row);
  void Commit();

 private:
  AtomicFile file_;
  std::string chunk_;
};

/// Writes `text` to `path` through an AtomicFile.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Removes what this command created: the folders EnsureFolder made (with all they hold)
/// and, after CountNewFilesAsOutputs, the files AtomicFile made anew — never anything that
/// was there before. main calls it when a command fails, so that it leaves nothing behind.
void RemoveCreatedOutputs();

/// What this command created so far stays, even if it then fails: for a campaign folder
/// once it holds a campaign (--resume finishes it), or one another process is using.
void KeepCreatedOutputs();

/// From now on a file that AtomicFile creates (where none was) is an output of the command,
/// which RemoveCreatedOutputs removes: for commands that write several files into a folder
/// that may exist already (report, studies). Not the campaign's: its campaign.txt must stay
/// beside the cases.csv it describes, which --resume finishes.
void CountNewFilesAsOutputs();

/// The hardware's thread count, at least 1.
int DefaultThreads();

/// Adds --threads N (1..kMaxThreads, default all cores) to `command`.
void AddThreadsOption(CLI::App& command, int& threads);

/// Creates the folder `path` (given as option --out) and its missing parents; throws
/// UsageError (naming the path and the OS's reason) if it cannot. The folders it makes are
/// the command's outputs (RemoveCreatedOutputs).
void EnsureFolder(const std::string& path);

/// Before any work: throws UsageError unless `path` (option --out) can be written as a file:
/// its folder exists, it is not itself a folder, and a file can be created there.
void CheckOutputFile(const std::string& path);

/// Runs `scenario`, writing its trace to the file `path` as the run goes (in constant
/// memory, through an AtomicFile). SIGINT or SIGTERM stops it: the partial file and what
/// the command created are removed and the program ends with status 130.
sim::RunResult RunTraced(const sim::Scenario& scenario, const std::string& path);

/// --case K and --seed S: a campaign's case K (its attitude, rate and dispersions) instead
/// of the configuration's run, and the campaign's seed (default campaign.seed).
struct CaseOptions {
  std::optional<long> case_index;
  std::optional<std::uint64_t> seed;
};

/// Adds --case and --seed to `command` (`what` ends --case's help: "instead of the test turn").
void AddCaseOptions(CLI::App& command, CaseOptions& options, const std::string& what);

/// The campaign's seed the options give (--seed, else campaign.seed).
std::uint64_t CampaignSeed(const io::Config& config, const CaseOptions& options);

/// The scenario to fly: the configuration's, or with --case its case of the campaign;
/// validated (sim::ValidateScenario). UsageError for --seed without --case.
sim::Scenario ScenarioOf(const io::Config& config, const CaseOptions& options);

/// Runs the program argv[0] (searched in PATH when it holds no '/') with exactly the
/// arguments `argv` — no shell sees them — and waits for it. Returns its exit status, or
/// 128 + N if signal N ended it; throws UsageError if it cannot be started.
int RunProgram(const std::vector<std::string>& argv);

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
  std::string finish_hint = "rerun with --resume to finish";  ///< after an interruption
};

/// Runs a campaign as `heliotrope campaign` does (printing its summary table).
void RunCampaign(const CampaignOptions& options);

/// The --config/--set/--estimator arguments that a rerun command must repeat.
std::string RerunSuffix(const ConfigOptions& config);

// Each subcommand registers itself on the application.
/// The unit direction that the option `option` gives as X,Y,Z (any length but zero); a
/// UsageError naming the option and its text otherwise.
Eigen::Vector3d DirectionOption(const std::string& option, const std::string& text);

void AddConfigCommand(CLI::App& app);
void AddCurrentsCommand(CLI::App& app);
void AddRecoverCommand(CLI::App& app);
void AddCharacteristicCommand(CLI::App& app);
void AddErrmapCommand(CLI::App& app);
void AddStudiesCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddCampaignCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);
void AddCompareCommand(CLI::App& app);
void AddReportCommand(CLI::App& app);
void AddReproduceCommand(CLI::App& app);
void AddEphemerisCommand(CLI::App& app);
void AddEnvironmentCommand(CLI::App& app);
void AddAlbedoCommand(CLI::App& app);
void AddAlbedoOrbitCommand(CLI::App& app);
void AddPlantCommand(CLI::App& app);
void AddFswCommand(CLI::App& app);
void AddReplayCommand(CLI::App& app);

}  // namespace heliotrope::cli

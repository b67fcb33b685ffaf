#include "apps/heliotrope/common.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <thread>
#include <utility>

#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/trace_csv.h"
#include "heliotrope/math/angles.h"

extern char** environ;  // the program's environment, passed on to what it runs

#include "apps/heliotrope/process.h"
#include "heliotrope/campaign/runner.h"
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
                  fmt::format("Sun-direction estimator, the config key estimator.name (default "
                              "tracking): {}",
                              fmt::join(estimation::EstimatorNames(), ", ")))
      ->check(EstimatorValidator());
}

std::vector<std::string> SingleReadingEstimatorNames() {
  std::vector<std::string> names;
  for (const std::string_view name : estimation::EstimatorNames()) {
    if (name != kHistoryEstimator) names.emplace_back(name);
  }
  return names;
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
  if (!IsSecondaryMpiRank()) {  // every rank of an mpirun loads it alike: rank 0 says
    for (const std::string& warning : config.warnings) {
      Note(fmt::format("heliotrope: warning: {}\n", warning));
    }
  }
  return config;
}

namespace {

namespace fs = std::filesystem;

// What this command created, oldest first: folders (removed with all they hold) and files.
std::mutex g_created_lock;
std::vector<std::string> g_created;
bool g_count_new_files = false;  // CountNewFilesAsOutputs

void NoteCreated(const std::string& path) {
  const std::lock_guard<std::mutex> guard(g_created_lock);
  g_created.push_back(path);
}

struct Stopped {};  // SIGINT or SIGTERM while a trace is written

// [bytes] The trace is written in pieces of about this size.
constexpr std::size_t kTraceChunkBytes = 1 << 18;

}  // namespace

std::string ShownPath(const std::string& path) {
  constexpr std::size_t kHead = 120, kTail = 60;
  const std::string line = io::OneLine(path);
  if (line.size() <= kHead + kTail + 3) return line;
  return line.substr(0, kHead) + "..." + line.substr(line.size() - kTail);
}

std::string FileErrorMessage(std::string_view what, const std::string& path, int errno_value) {
  return fmt::format("cannot {} '{}': {}", what, ShownPath(path), std::strerror(errno_value));
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), temporary_(path_ + ".partial") {
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw UsageError(FileErrorMessage("write", path_, errno));
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(temporary_.c_str());
  }
}

void AtomicFile::Write(std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd_, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw UsageError(FileErrorMessage("write", path_, errno));
    text.remove_prefix(static_cast<std::size_t>(n));
  }
}

void AtomicFile::Commit() {
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw UsageError(FileErrorMessage("write", path_, error));
  }
  struct stat before {};
  const bool existed = ::lstat(path_.c_str(), &before) == 0;
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw UsageError(FileErrorMessage("write", path_, error));
  }
  if (!existed && g_count_new_files) NoteCreated(path_);
}

TraceFile::TraceFile(const std::string& path)
    : file_(path), chunk_(std::string(io::kTraceHeader) + "\n") {
  chunk_.reserve(kTraceChunkBytes + 4096);
}

void TraceFile::Add(const sim::TraceRow& row) {
  io::AppendTraceRow(row, &chunk_);
  if (chunk_.size() >= kTraceChunkBytes) {
    file_.Write(chunk_);
    chunk_.clear();
  }
}

void TraceFile::Commit() {
  file_.Write(chunk_);
  file_.Commit();
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.Write(text);
  file.Commit();
}

void CountNewFilesAsOutputs() { g_count_new_files = true; }

void RemoveCreatedOutputs() {
  const std::lock_guard<std::mutex> guard(g_created_lock);
  for (auto it = g_created.rbegin(); it != g_created.rend(); ++it) {
    std::error_code ignored;
    fs::remove_all(*it, ignored);
  }
  g_created.clear();
}

void KeepCreatedOutputs() {
  const std::lock_guard<std::mutex> guard(g_created_lock);
  g_created.clear();
}

sim::RunResult RunTraced(const sim::Scenario& scenario, const std::string& path) {
  const WatchInterrupts watch;  // before the file exists: an interruption then removes it
  try {
    TraceFile file(path);
    const sim::RunResult result = sim::RunSimulation(scenario, [&](const sim::TraceRow& row) {
      if (Interrupted()) throw Stopped{};
      file.Add(row);
    });
    if (Interrupted()) throw Stopped{};
    file.Commit();
    return result;
  } catch (const Stopped&) {
    Note(fmt::format("interrupted: {} was not written\n", ShownPath(path)));
    throw ExitRequest{130, true};
  }
}

void AddCaseOptions(CLI::App& command, CaseOptions& options, const std::string& what) {
  command
      .add_option("--case", options.case_index,
                  "Run case K of a campaign (its attitude, rate and dispersions) " + what)
      ->check(IntegerIn(0, std::numeric_limits<long>::max()));
  command
      .add_option("--seed", options.seed,
                  "The campaign's seed, with --case (default: campaign.seed)")
      ->check(IntegerIn(0, io::kMaxSeed));
}

std::uint64_t CampaignSeed(const io::Config& config, const CaseOptions& options) {
  return options.seed.value_or(config.campaign_seed);
}

sim::Scenario ScenarioOf(const io::Config& config, const CaseOptions& options) {
  if (options.seed && !options.case_index)
    throw UsageError("--seed goes with --case K (a campaign's case)");
  const sim::Scenario scenario =
      options.case_index ? campaign::MakeCase(config.scenario, config.dispersion,
                                              CampaignSeed(config, options), *options.case_index)
                         : config.scenario;
  sim::ValidateScenario(scenario);
  return scenario;
}

int RunProgram(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  std::fflush(stdout);  // what was printed comes before what the program prints
  pid_t pid = 0;
  const int error = ::posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (error != 0) {
    throw UsageError(
        fmt::format("cannot start '{}': {}", ShownPath(argv[0]), std::strerror(error)));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw UsageError(
          fmt::format("cannot wait for '{}': {}", ShownPath(argv[0]), std::strerror(errno)));
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

void AddThreadsOption(CLI::App& command, int& threads) {
  command.add_option("--threads", threads, "Worker threads (default: all cores)")
      ->check(IntegerIn(1, kMaxThreads));
}

void EnsureFolder(const std::string& path) {
  // One level at a time, so that what is created is known (RemoveCreatedOutputs).
  fs::path prefix;
  for (const fs::path& part : fs::path(path)) {
    prefix /= part;
    std::error_code error;
    if (fs::exists(prefix, error)) continue;
    if (fs::create_directory(prefix, error)) {
      NoteCreated(prefix.string());
    } else if (error) {
      throw UsageError(
          fmt::format("--out {}: cannot create the folder: {}", ShownPath(path), error.message()));
    }
  }
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::is_directory(status)) {
    throw UsageError(fmt::format("--out {}: cannot create the folder: {}", ShownPath(path),
                                 fs::exists(status) ? "a file has that name"
                                 : error            ? error.message()
                                                    : std::strerror(ENOENT)));
  }
}

void CheckOutputFile(const std::string& path) {
  if (path.empty()) throw UsageError("--out '': an empty path; a file path is needed");
  std::error_code error;
  if (fs::is_directory(path, error)) {
    throw UsageError(fmt::format(
        "--out {}: is a folder; a file path in an existing folder is needed", ShownPath(path)));
  }
  // The file is renamed into place at the end: a device, a FIFO or a socket there would be
  // replaced, not written.
  const std::string kind = io::DescribeNonRegular(path);
  if (!kind.empty() && kind != "missing") {
    throw UsageError(fmt::format("--out {}: is {}, not a regular file; a file path is needed",
                                 ShownPath(path), kind));
  }
  // A file made and removed at once: what the write at the end would meet (a missing
  // folder, a name too long, a folder where nobody may write).
  const std::string probe = path + ".partial";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int reason = errno;
    const fs::path parent = fs::path(path).parent_path();
    if ((reason == ENOENT || reason == ENOTDIR) && !parent.empty()) {
      throw UsageError(fmt::format(
          "--out {}: cannot write: {} is not an existing folder; a file path in an existing "
          "folder is needed",
          ShownPath(path), ShownPath(parent.string())));
    }
    throw UsageError(
        fmt::format("--out {}: cannot write: {}", ShownPath(path), std::strerror(reason)));
  }
  ::close(fd);
  ::unlink(probe.c_str());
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

Eigen::Vector3d DirectionOption(const std::string& option, const std::string& text) {
  const auto v = io::ParseNumberList(text, 3);
  if (!v) throw UsageError(fmt::format("{} '{}' is not three numbers X,Y,Z", option, text));
  const Eigen::Vector3d direction((*v)[0], (*v)[1], (*v)[2]);
  if (auto unit = TryNormalize(direction)) return *unit;
  throw UsageError(fmt::format("{} '{}' {}", option, text,
                               direction.allFinite()
                                   ? "is zero: give a direction, any length but zero"
                                   : "has a non-finite component: all three must be finite"));
}

}  // namespace heliotrope::cli

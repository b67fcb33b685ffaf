// `heliotrope campaign`: the 10,000-case Monte Carlo proof (docs/specification.md §6), threaded,
// streamed to cases.csv as cases finish, resumable after any interruption. The folder's files are
// io::CampaignStore's, the ranks of an mpirun launch mpi::World's; here are the folder lock,
// the signals, the progress bar and the messages.

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "apps/heliotrope/campaign_report.h"
#include "apps/heliotrope/common.h"
#include "apps/heliotrope/folder_lock.h"
#include "apps/heliotrope/process.h"
#include "heliotrope/campaign/runner.h"
#include "heliotrope/campaign/summary.h"
#include "heliotrope/io/campaign_store.h"
#include "heliotrope/io/format.h"
#include "heliotrope/mpi/world.h"

namespace heliotrope::cli {
namespace {

// Progress on stderr: a bar redrawn in place on a terminal, a plain line every 5 s elsewhere.
class Progress {
 public:
  Progress(long total, long already)
      : total_(total), already_(already), tty_(::isatty(STDERR_FILENO) == 1) {
    thread_ = std::jthread([this](std::stop_token stop) { Loop(stop); });
  }
  ~Progress() {
    thread_.request_stop();
    thread_.join();
    if (std::uncaught_exceptions() == 0) Print(true);  // a failure says only why
  }
  void Count(bool success) {
    done_.fetch_add(1);
    if (success) successes_.fetch_add(1);
  }

 private:
  void Loop(std::stop_token stop) {
    auto last = std::chrono::steady_clock::now();
    while (!stop.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(tty_ ? 250 : 100));
      const auto now = std::chrono::steady_clock::now();
      if (tty_ || now - last >= std::chrono::seconds(5)) {
        Print(false);
        last = now;
      }
    }
  }
  void Print(bool final) {
    const long done = done_.load() + already_;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done_.load()) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(width * static_cast<double>(done) /
                                        static_cast<double>(std::max(1L, total_)));
    const std::string line =
        fmt::format("[{}{}] {}/{} ({:.0f}%) {:.0f} cases/s, ETA {:.1f} s, {} successes",
                    std::string(static_cast<std::size_t>(filled), '#'),
                    std::string(static_cast<std::size_t>(width - filled), '-'), done, total_,
                    100.0 * static_cast<double>(done) / static_cast<double>(std::max(1L, total_)),
                    rate, eta, successes_.load() + already_successes_);
    Note(tty_ ? fmt::format("\r{}{}", line, final ? "\n" : "") : line + "\n");
  }

 public:
  long already_successes_ = 0;

 private:
  long total_, already_;
  bool tty_;
  std::atomic<long> done_{0}, successes_{0};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::jthread thread_;
};

// The message of a folder the campaign cannot use, in the command's words.
UsageError FolderProblem(const io::CampaignFolderError& e, const CampaignOptions& o,
                         const io::CampaignStore& store) {
  using Kind = io::CampaignFolderError::Kind;
  switch (e.kind()) {
    case Kind::kNotRegular:
      return UsageError(fmt::format("--out {}: {}; remove it or choose another --out",
                                    io::OneLine(o.out), e.what()));
    case Kind::kHoldsCampaign:
      return UsageError(
          fmt::format("{} exists: add --resume to finish that campaign, or choose another --out",
                      io::OneLine(e.path())));
    case Kind::kNoFingerprint:
      return UsageError(fmt::format(
          "--resume: {} is missing, so what made {} cannot be checked; rerun the campaign into "
          "another --out",
          io::OneLine(e.path()), io::OneLine(store.cases_csv())));
    case Kind::kOtherCampaign:
      return UsageError(
          fmt::format("--resume: the configuration, cases or seed differ from those in {}; resume "
                      "with the same options",
                      io::OneLine(e.path())));
    case Kind::kUnreadable:
      return UsageError(fmt::format("--resume: {}", e.what()));
    case Kind::kUnusableRows:
      break;
  }
  return UsageError(
      fmt::format("--resume: {}/{}; nothing was changed", io::OneLine(e.path()), e.what()));
}

// Rank 0's preparation: the folder, its lock (held from before anything in it is read until
// the summary), its campaign (checked and read on --resume) and cases.csv open to append;
// the cases still to run.
std::vector<long> Prepare(const CampaignOptions& o, const std::string& fingerprint,
                          std::optional<FolderLock>* lock, io::CampaignStore* store) {
  EnsureFolder(o.out);
  lock->emplace(o.out, "campaign.lock");
  TestHook("campaign-locked");
  try {
    store->Load(fingerprint, o.resume);
  } catch (const io::CampaignFolderError& error) {
    throw FolderProblem(error, o, *store);
  }
  WriteFileAtomically(store->fingerprint_txt(), fingerprint);
  KeepCreatedOutputs();  // from here on the folder holds a campaign that --resume finishes
  try {
    store->OpenForAppend();
  } catch (const io::CampaignWriteError& error) {
    throw UsageError(error.what());
  }
  std::vector<long> todo = store->Todo();
  if (store->loaded_cases() > 0) {
    Note(fmt::format("resuming: {} cases done, {} to run\n", store->loaded_cases(), todo.size()));
  }
  return todo;
}

// Rank 0 prepares and tells the others what to run (or that it failed, and why not).
std::vector<long> PrepareOnRankZero(const CampaignOptions& o, const std::string& fingerprint,
                                    const mpi::World& world, std::optional<FolderLock>* lock,
                                    io::CampaignStore* store) {
  std::vector<long> todo;
  int status = 0;
  std::optional<UsageError> failure;
  if (world.rank() == 0) {
    try {
      todo = Prepare(o, fingerprint, lock, store);
    } catch (const UsageError& error) {
      status = 1;
      failure = error;
    }
  }
  if (!world.Share(&status, &todo)) {
    if (failure) throw *failure;
    throw ExitRequest{2};
  }
  return todo;
}

// Runs `todo` across the world; on rank 0 appends each record to the store as it comes.
void RunAll(const CampaignOptions& o, const io::Config& config, std::uint64_t seed,
            const mpi::World& world, const std::vector<long>& todo, io::CampaignStore* store,
            double* simulated_s) {
  const auto stop = [] { return Interrupted(); };
  if (world.rank() != 0) {
    mpi::RunCasesOnWorld(world, config.scenario, config.dispersion, seed, todo, o.threads, {},
                         stop);
    return;
  }
  Progress progress(static_cast<long>(todo.size()) + store->loaded_cases(), store->loaded_cases());
  progress.already_successes_ = store->loaded_successes();
  const auto hook = [](std::string_view what) {
    TestHook(what == "reason" ? "campaign-reason-written" : "campaign-row-written");
  };
  const auto keep = [&](const campaign::CaseRecord& r) {
    try {
      store->Append(r, hook);
    } catch (const io::CampaignWriteError& error) {
      throw UsageError(error.what());
    }
    *simulated_s += r.sim_time_s;
    progress.Count(r.success);
  };
  mpi::RunCasesOnWorld(world, config.scenario, config.dispersion, seed, todo, o.threads, keep,
                       stop);
}

// The summary: summary.json, the table and where the files are.
void Finish(const CampaignOptions& o, const io::CampaignStore& store, const CampaignRun& run,
            int ranks) {
  const campaign::CampaignSummary summary = campaign::Summarize(store.records());
  WriteFileAtomically(store.summary_json(), SummaryJson(summary, run));
  fmt::print("{}", SummaryTable(summary, run));
  if (ranks > 1) fmt::print("({} MPI ranks of {} threads each)\n", ranks, o.threads);
  if (summary.internal_failures > 0) {
    fmt::print("wrote {}, {} and {}\n", store.cases_csv(), store.failures_csv(),
               store.summary_json());
  } else {
    fmt::print("wrote {} and {}\n", store.cases_csv(), store.summary_json());
  }
}

std::unique_ptr<mpi::World> StartWorld() {
  try {
    return std::make_unique<mpi::World>();
  } catch (const mpi::WorldError& error) {
    throw UsageError(error.what());
  }
}

}  // namespace

std::string RerunSuffix(const ConfigOptions& config) {
  std::string suffix;
  if (config.config_path) suffix += fmt::format(" --config {}", *config.config_path);
  for (const std::string& set : config.sets) suffix += fmt::format(" --set '{}'", set);
  if (config.estimator) suffix += fmt::format(" --estimator {}", *config.estimator);
  return suffix;
}

void RunCampaign(const CampaignOptions& o) {
  const WatchInterrupts watch;  // from the start: a signal now still ends the run cleanly
  TestHook("campaign-start");
  const std::unique_ptr<mpi::World> world = StartWorld();
  const io::Config config = Load(o.config);
  const long cases = o.cases.value_or(config.cases);
  const std::uint64_t seed = o.seed.value_or(config.campaign_seed);
  CheckCases(cases);
  std::optional<FolderLock> lock;
  io::CampaignStore store(o.out, seed, cases);
  const std::vector<long> todo =
      PrepareOnRankZero(o, io::CampaignFingerprint(config, cases, seed), *world, &lock, &store);
  double simulated_s = 0.0;
  const auto start = std::chrono::steady_clock::now();
  RunAll(o, config, seed, *world, todo, &store, &simulated_s);
  if (world->rank() != 0) return;
  store.Close();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (Interrupted() && static_cast<long>(store.records().size()) < cases) {
    Note(fmt::format("interrupted: {} of {} cases are in {}; {}\n", store.records().size(), cases,
                     io::OneLine(store.cases_csv()), o.finish_hint));
    throw ExitRequest{130};
  }
  const CampaignRun run{
      cases,  seed,        o.threads * world->size(), static_cast<long>(todo.size()),
      wall_s, simulated_s, RerunSuffix(o.config)};
  Finish(o, store, run, world->size());
}

void AddCampaignCommand(CLI::App& app) {
  auto* command = app.add_subcommand("campaign",
                                     "The Monte Carlo campaign (docs/specification.md section 6): "
                                     "random attitudes, rates and dispersions");
  auto options = std::make_shared<CampaignOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--cases", options->cases, "Number of cases (default: campaign.cases, 10000)")
      ->check(IntegerIn(1, io::kMaxCases));
  command->add_option("--seed", options->seed, "Campaign seed (default: campaign.seed, 1)")
      ->check(IntegerIn(0, io::kMaxSeed));
  AddThreadsOption(*command, options->threads);
  AddEstimatorOption(*command, options->config);
  command->add_option("--out", options->out,
                      "Folder for cases.csv, summary.json, campaign.txt (default campaign)");
  command->add_flag("--resume", options->resume,
                    "Finish an interrupted campaign in --out: run only the missing cases");
  command->callback([options] { RunCampaign(*options); });
}

}  // namespace heliotrope::cli

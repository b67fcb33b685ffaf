#include "apps/heliotrope/campaign_run.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <string_view>

#include "apps/heliotrope/process.h"
#include "heliotrope/campaign/runner.h"
#include "heliotrope/io/format.h"

namespace heliotrope::cli {

Progress::Progress(long total) : total_(total), tty_(::isatty(STDERR_FILENO) == 1) {
  thread_ = std::jthread([this](std::stop_token stop) { Loop(stop); });
}

Progress::~Progress() {
  thread_.request_stop();
  thread_.join();
  if (std::uncaught_exceptions() == 0) Print(true);  // a failure says only why
}

void Progress::Already(long cases, long successes) {
  already_.fetch_add(cases);
  already_successes_.fetch_add(successes);
}

void Progress::Count(bool success) {
  done_.fetch_add(1);
  if (success) successes_.fetch_add(1);
}

void Progress::Loop(std::stop_token stop) {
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

void Progress::Print(bool final) {
  const long done = done_.load() + already_.load();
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
                  rate, eta, successes_.load() + already_successes_.load());
  Note(tty_ ? fmt::format("\r{}{}", line, final ? "\n" : "") : line + "\n");
}

namespace {

// The message of a folder the campaign cannot use, in the command's words.
UsageError FolderProblem(const io::CampaignFolderError& e, const std::string& out,
                         const io::CampaignStore& store) {
  using Kind = io::CampaignFolderError::Kind;
  switch (e.kind()) {
    case Kind::kNotRegular:
      return UsageError(fmt::format("--out {}: {}; remove it or choose another --out",
                                    io::OneLine(out), e.what()));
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
std::vector<long> Prepare(const std::string& fingerprint, CampaignFolder* folder) {
  io::CampaignStore& store = *folder->store;
  EnsureFolder(folder->out);
  folder->lock.emplace(folder->out, "campaign.lock");
  TestHook("campaign-locked");
  try {
    store.Load(fingerprint, folder->resume);
  } catch (const io::CampaignFolderError& error) {
    throw FolderProblem(error, folder->out, store);
  }
  WriteFileAtomically(store.fingerprint_txt(), fingerprint);
  KeepCreatedOutputs();  // from here on the folder holds a campaign that --resume finishes
  try {
    store.OpenForAppend();
  } catch (const io::CampaignWriteError& error) {
    throw UsageError(error.what());
  }
  std::vector<long> todo = store.Todo();
  if (store.loaded_cases() > 0) {
    Note(fmt::format("resuming: {} cases done, {} to run\n", store.loaded_cases(), todo.size()));
  }
  return todo;
}

}  // namespace

std::vector<long> PrepareCampaignFolder(const std::string& fingerprint, std::uint64_t seed,
                                        long cases, const mpi::World& world,
                                        CampaignFolder* folder) {
  folder->store = std::make_unique<io::CampaignStore>(folder->out, seed, cases);
  std::vector<long> todo;
  int status = 0;
  std::optional<UsageError> failure;
  if (world.rank() == 0) {
    try {
      todo = Prepare(fingerprint, folder);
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

void RunCampaignCases(const io::Config& config, std::uint64_t seed, int threads,
                      const mpi::World& world, const std::vector<long>& todo,
                      io::CampaignStore* store, Progress* progress, double* simulated_s) {
  const auto stop = [] { return Interrupted(); };
  if (world.rank() != 0) {
    mpi::RunCasesOnWorld(world, config.scenario, config.dispersion, seed, todo, threads, {}, stop);
    return;
  }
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
    progress->Count(r.success);
  };
  mpi::RunCasesOnWorld(world, config.scenario, config.dispersion, seed, todo, threads, keep, stop);
}

std::unique_ptr<mpi::World> StartWorld() {
  try {
    return std::make_unique<mpi::World>();
  } catch (const mpi::WorldError& error) {
    throw UsageError(error.what());
  }
}

}  // namespace heliotrope::cli

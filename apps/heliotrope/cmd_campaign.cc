// `heliotrope campaign`: the 10,000-case Monte Carlo proof (docs/specification.md §6), threaded,
// streamed to cases.csv as cases finish, resumable after any interruption. The folder's files are
// io::CampaignStore's, the ranks of an mpirun launch mpi::World's; the folder lock, the progress
// bar and running the cases are campaign_run.h's (shared with `sweep`); here are the signals,
// the summary and the messages.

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
#include "apps/heliotrope/campaign_run.h"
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

// Runs `todo` with one progress bar (on rank 0) over the campaign's cases.
void RunAll(const CampaignOptions& o, const io::Config& config, std::uint64_t seed,
            const mpi::World& world, const std::vector<long>& todo, io::CampaignStore* store,
            double* simulated_s) {
  std::optional<Progress> progress;
  if (world.rank() == 0) {
    progress.emplace(static_cast<long>(todo.size()) + store->loaded_cases());
    progress->Already(store->loaded_cases(), store->loaded_successes());
  }
  RunCampaignCases(config, seed, o.threads, world, todo, store, progress ? &*progress : nullptr,
                   simulated_s);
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

}  // namespace

std::string RerunSuffix(const ConfigOptions& config) {
  return io::RerunArguments(config.config_path, config.sets, config.estimator);
}

void RunCampaign(const CampaignOptions& o) {
  const WatchInterrupts watch;  // from the start: a signal now still ends the run cleanly
  TestHook("campaign-start");
  const std::unique_ptr<mpi::World> world = StartWorld();
  const io::Config config = Load(o.config);
  const long cases = o.cases.value_or(config.cases);
  const std::uint64_t seed = o.seed.value_or(config.campaign_seed);
  CheckCases(cases);
  CampaignFolder folder{o.out, o.resume, std::nullopt, nullptr};
  const std::vector<long> todo = PrepareCampaignFolder(io::CampaignFingerprint(config, cases, seed),
                                                       seed, cases, *world, &folder);
  io::CampaignStore& store = *folder.store;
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

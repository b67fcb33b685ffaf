#pragma once
/// summary.json, the campaign's summary (docs/campaign.md), as `heliotrope campaign` writes it
/// and the Python module's campaign returns it; the command that reruns one of its cases.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "heliotrope/campaign/summary.h"
#include "heliotrope/io/json.h"

namespace heliotrope::io {

/// How a campaign was run, beside what its cases gave.
struct CampaignRun {
  long cases;
  std::uint64_t seed;
  int threads;
  long cases_run;          ///< cases this invocation ran (fewer than `cases` on --resume)
  double wall_s;           ///< of this invocation
  double simulated_s;      ///< of the cases it ran
  std::string rerun_args;  ///< the --config/--set arguments to repeat in a rerun command
};

/// The arguments that give a rerun the campaign's configuration: " --config PATH", one
/// " --set 'KEY=VALUE'" per setting, " --estimator NAME"; empty for the defaults.
std::string RerunArguments(const std::optional<std::string>& config_path,
                           const std::vector<std::string>& sets,
                           const std::optional<std::string>& estimator);

/// The rerun command of case k: `heliotrope simulate --case K --seed S` and the arguments.
std::string RerunCommand(const CampaignRun& run, long case_index);

/// summary.json's object: the groups (all, by the start, by fault class) with their success
/// rates, Wilson intervals and distributions, the worst cases with their rerun commands, the
/// internal failures, the inconsistent readings and the run's timing.
Json CampaignSummaryJson(const campaign::CampaignSummary& summary, const CampaignRun& run);

}  // namespace heliotrope::io

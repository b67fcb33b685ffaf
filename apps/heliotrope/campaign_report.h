#pragma once
// The campaign summary as JSON (summary.json) and as the table the command prints.

#include <cstdint>
#include <string>

#include "heliotrope/campaign/summary.h"

namespace heliotrope::cli {

struct CampaignRun {
  long cases;
  std::uint64_t seed;
  int threads;
  long cases_run;          ///< cases this invocation ran (fewer than `cases` on --resume)
  double wall_s;           ///< of this invocation
  double simulated_s;      ///< of the cases it ran
  std::string rerun_args;  ///< the --config/--set arguments to repeat in a rerun command
};

/// The rerun command of case k.
std::string RerunCommand(const CampaignRun& run, long case_index);

std::string SummaryJson(const campaign::CampaignSummary& summary, const CampaignRun& run);
std::string SummaryTable(const campaign::CampaignSummary& summary, const CampaignRun& run);

}  // namespace heliotrope::cli

// `heliotrope simulate`: one run of the CSO mode (docs/specification.md §4-5), by default the
// paper's test turn (Figs. 9-11): the Sun first seen at α = 85°, φ = 30°; with --case K, a
// campaign's case.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iterator>
#include <limits>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/summaries.h"
#include "heliotrope/campaign/runner.h"
#include "heliotrope/io/cases_csv.h"
#include "heliotrope/io/json.h"
#include "heliotrope/io/run_json.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::cli {
namespace {

struct SimulateOptions {
  ConfigOptions config;
  CaseOptions run;
  std::optional<std::string> out;
  bool json = false;
};

void Run(const SimulateOptions& options) {
  const io::Config config = Load(options.config);
  const std::uint64_t campaign_seed = CampaignSeed(config, options.run);
  const sim::Scenario scenario =
      ScenarioOf(config, options.run);  // one that cannot run makes no folder
  if (options.out) EnsureFolder(*options.out);
  const auto start = std::chrono::steady_clock::now();
  const sim::RunResult result =
      options.out ? RunTraced(scenario, *options.out + "/trace.csv") : sim::RunSimulation(scenario);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.json) {
    fmt::print("{}\n", io::WriteJson(io::RunSummaryJson(scenario, result)));
    return;
  }
  PrintRun(config, result, wall_s);
  if (options.out) fmt::print("wrote {}/trace.csv\n", *options.out);
  if (options.run.case_index) {
    fmt::print("cases.csv row:\n{}\n{}", io::kCasesHeader,
               io::FormatCaseRow(
                   campaign::MakeRecord(scenario, result, campaign_seed, *options.run.case_index)));
  }
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto* command =
      app.add_subcommand("simulate",
                         "One simulated turn to the Sun and hold (docs/specification.md sections "
                         "4-5; the paper's Figs. 9-11)");
  auto options = std::make_shared<SimulateOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--out", options->out, "Folder for trace.csv (one row per control cycle)");
  command->add_flag("--json", options->json, "Print the summary as one JSON object");
  AddEstimatorOption(*command, options->config);
  AddCaseOptions(*command, options->run, "instead of the test turn");
  command->callback([options] { Run(*options); });
}

}  // namespace heliotrope::cli

// `heliotrope report --out DIR [--cases N]`: runs the studies, the test turn and a campaign,
// writes their data into DIR, then draws the figures and report.html with
// tools/plot/report.py (Debian's python3-matplotlib). The script only draws what the C++
// wrote; every figure names the command that made its data (DIR/manifest.json).

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/folder_lock.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/study_csv.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/study/characteristic.h"
#include "heliotrope/study/error_map.h"

#ifndef HELIOTROPE_PLOT_SCRIPT
#define HELIOTROPE_PLOT_SCRIPT "tools/plot/report.py"
#endif

namespace heliotrope::cli {
namespace {

struct ReportOptions {
  ConfigOptions config;
  std::string out = "report";
  std::optional<long> cases;
  int threads = DefaultThreads();
};

namespace fs = std::filesystem;

// A report rerun into its folder with the same configuration rewrites the same files and
// reuses (or finishes) its campaign; one of another configuration would leave a mix of the
// two, so it is refused before anything is written. report.txt (written first) and the
// campaign's campaign.txt hold what the report depends on.
void CheckReportFolder(const std::string& out, const std::string& fingerprint) {
  for (const char* stamp : {"report.txt", "campaign/campaign.txt"}) {
    const fs::path path = fs::path(out) / stamp;
    std::error_code error;
    if (!fs::exists(path, error)) continue;
    std::string text;
    try {
      text = io::ReadRegularFile(path.string());
    } catch (const io::FileError& e) {
      throw UsageError(fmt::format("--out {}: {}", ShownPath(out), e.what()));
    }
    if (text == fingerprint) continue;
    throw UsageError(fmt::format(
        "--out {} holds a report made with another configuration, --cases or seed (its {} "
        "differs): choose another --out, or delete that folder to replace its report",
        ShownPath(out), stamp));
  }
}

// The plotting program's command line as messages show it: each argument in quotes.
std::string Shown(const std::vector<std::string>& command) {
  std::string text;
  for (const std::string& arg : command) {
    if (!text.empty()) text += ' ';
    text += '\'';
    text += ShownPath(arg);
    text += '\'';
  }
  return text;
}

// Runs the plotting program with `arg`; if it fails, the report ends with its status.
void Plot(std::vector<std::string> command, const std::string& arg) {
  command.push_back(arg);
  int status = 0;
  try {
    status = RunProgram(command);
  } catch (const UsageError& error) {
    throw UsageError(fmt::format("{} (the plotting program: HELIOTROPE_PYTHON or /usr/bin/python3)",
                                 error.what()));
  }
  if (status != 0) {
    fmt::print(stderr,
               "heliotrope: error: drawing the figures failed: {} exited with status {} "
               "(python3-matplotlib from Debian is needed; tools/deps.sh installs it)\n",
               Shown(command), status);
    throw ExitRequest{status, true};
  }
}

void Run(const ReportOptions& o) {
  const io::Config config = Load(o.config);
  const long cases = o.cases.value_or(config.cases);
  CheckCases(cases);  // before the studies, not after them
  const std::string fingerprint = CampaignFingerprint(config, cases, config.campaign_seed);
  EnsureFolder(o.out);
  const FolderLock lock(o.out, "report.lock");  // one report per folder at a time
  CheckReportFolder(o.out, fingerprint);
  CountNewFilesAsOutputs();  // a failed report leaves none of its files in an older folder
  WriteFileAtomically(o.out + "/report.txt", fingerprint);
  // The plotting program runs with an argument vector: no shell sees the folder's name.
  const char* python = std::getenv("HELIOTROPE_PYTHON");
  const std::vector<std::string> plot = {python ? python : "/usr/bin/python3",
                                         HELIOTROPE_PLOT_SCRIPT};
  Plot(plot, "--check");  // matplotlib is there, before the work
  const sensor::PyramidSensor sensor(config.sensor);
  const std::string args = RerunSuffix(o.config);
  std::string manifest = "{\"figures\":{";
  bool first = true;
  const auto figure = [&](const std::string& name, const std::string& command) {
    manifest +=
        fmt::format("{}{}:{}", first ? "" : ",", io::JsonString(name), io::JsonString(command));
    first = false;
  };

  fmt::print("report: the characteristic (Figs. 4-5)\n");
  WriteFileAtomically(o.out + "/characteristic.csv",
                      io::CharacteristicCsv(study::ComputeCharacteristic(sensor, 0.1)));
  figure("fig4", "heliotrope characteristic --step 0.1 --out characteristic.csv" + args);
  figure("fig5", "heliotrope characteristic --step 0.1 --out characteristic.csv" + args);

  fmt::print("report: the error maps (Figs. 6-7), one per estimator\n");
  for (const char* name : {"paper", "model", "wls"}) {
    const auto estimator = estimation::MakeEstimator(name, sensor);
    WriteFileAtomically(fmt::format("{}/errmap_{}.csv", o.out, name),
                        io::ErrorMapCsv(study::ComputeErrorMap(sensor, *estimator,
                                                               study::ErrorMapGrid{}, o.threads)));
  }
  const std::string errmaps =
      "heliotrope errmap --estimator E --out errmap_E.csv for E = paper, model, wls" + args;
  figure("fig6", errmaps);
  figure("fig7", errmaps);

  fmt::print("report: the test turn (Figs. 9-11), with the paper's estimator and with tracking\n");
  for (const char* name : {"paper", "tracking"}) {
    sim::Scenario s = config.scenario;
    s.estimator_name = name;
    const std::string folder = fmt::format("{}/turn_{}", o.out, name);
    EnsureFolder(folder);
    RunTraced(s, folder + "/trace.csv");
  }
  const std::string turns =
      "heliotrope simulate --estimator E --out turn_E for E = paper, tracking" + args;
  figure("fig9", turns);
  figure("fig10", turns);
  figure("fig11", "heliotrope simulate --estimator paper --out turn_paper" + args);

  CampaignOptions c;
  c.config = o.config;
  c.cases = o.cases;
  c.threads = o.threads;
  c.out = o.out + "/campaign";
  c.resume = true;  // a report rerun into the same folder finishes or reuses its campaign
  c.finish_hint = "rerun the same report command to finish";
  fmt::print("report: the campaign\n");
  RunCampaign(c);
  const std::string campaign =
      fmt::format("heliotrope campaign --cases {} --out campaign{}", cases, args);
  for (const char* name :
       {"campaign_time", "campaign_fuel", "campaign_time_vs_alpha", "campaign_success"}) {
    figure(name, campaign);
  }
  manifest += "},\"parameters\":[";
  for (std::size_t k = 0; k < config.resolved.size(); ++k) {
    const auto& key = config.resolved[k];
    manifest += fmt::format("{}[{},{},{}]", k == 0 ? "" : ",", io::JsonString(key.key),
                            io::JsonString(key.value), io::JsonString(key.origin));
  }
  manifest += fmt::format(
      "],\"command\":{}}}\n",
      io::JsonString(fmt::format("heliotrope report --out {} --cases {}{}", o.out, cases, args)));
  WriteFileAtomically(o.out + "/manifest.json", manifest);

  fmt::print("report: drawing the figures ({})\n", Shown({plot[0], plot[1], o.out}));
  Plot(plot, o.out);
  fmt::print("report: {}/report.html\n", o.out);
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  auto* command = app.add_subcommand("report",
                                     "Run the studies, the test turn and a campaign; write their "
                                     "figures (PNG, SVG) and report.html");
  auto o = std::make_shared<ReportOptions>();
  AddConfigOptions(*command, o->config);
  command->add_option("--out", o->out, "Folder for the report (default report)");
  command->add_option("--cases", o->cases, "Campaign cases (default: campaign.cases, 10000)")
      ->check(IntegerIn(1, io::kMaxCases));
  AddThreadsOption(*command, o->threads);
  command->callback([o] { Run(*o); });
}

}  // namespace heliotrope::cli

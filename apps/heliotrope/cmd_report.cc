// `heliotrope report --out DIR [--cases N] [--sweep SWEEP]...`: runs the studies, the test turn
// and a campaign, and adds the failure envelope of each sweep folder given;
// writes their data into DIR, then draws the figures and report.html with
// tools/plot/report.py (Debian's python3-matplotlib). The script only draws what the C++
// wrote; every figure names the command that made its data (DIR/manifest.json). Last, the
// paper's figures beside this run's, each with the command that reproduces ours.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/heliotrope/campaign_report.h"
#include "apps/heliotrope/common.h"
#include "apps/heliotrope/folder_lock.h"
#include "apps/heliotrope/replay.h"
#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/campaign/summary.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/campaign_store.h"
#include "heliotrope/io/cases_csv.h"
#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/json.h"
#include "heliotrope/io/study_csv.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/study/albedo_orbit.h"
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
  std::vector<std::string> sweeps;  ///< --sweep DIR: folders `heliotrope sweep` wrote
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

// What the report writes into its folder, and manifest.json's account of it: for each figure
// the command that makes its data.
class Report {
 public:
  Report(const ReportOptions& o, const io::Config& config)
      : o_(o), config_(config), sensor_(config.sensor), args_(RerunSuffix(o.config)) {}

  // Figs. 4-5 and 6-7: the characteristic and an error map per estimator.
  void WriteStudies() {
    fmt::print("report: the characteristic (Figs. 4-5)\n");
    WriteFileAtomically(o_.out + "/characteristic.csv",
                        io::CharacteristicCsv(study::ComputeCharacteristic(sensor_, 0.1)));
    Figure("fig4", "heliotrope characteristic --step 0.1 --out characteristic.csv");
    Figure("fig5", "heliotrope characteristic --step 0.1 --out characteristic.csv");
    fmt::print("report: the error maps (Figs. 6-7), one per estimator\n");
    for (const std::string& name : error_maps_) {
      const auto estimator = estimation::MakeEstimator(name, sensor_);
      std::vector<study::ErrorMapRow> rows =
          study::ComputeErrorMap(sensor_, *estimator, study::ErrorMapGrid{}, o_.threads);
      WriteFileAtomically(fmt::format("{}/errmap_{}.csv", o_.out, name), io::ErrorMapCsv(rows));
      if (name == kPaper) paper_map_ = std::move(rows);  // for the paper's figures
    }
    const std::string errmaps =
        fmt::format("heliotrope errmap --estimator E --out errmap_E.csv for E = {}",
                    fmt::join(error_maps_, ", "));
    Figure("fig6", errmaps);
    Figure("fig7", errmaps);
  }

  // Figs. 9-11: the test turn, with the paper's estimator and with tracking.
  void WriteTurns() {
    fmt::print(
        "report: the test turn (Figs. 9-11), with the paper's estimator and with tracking\n");
    for (const std::string& name : turns_) {
      sim::Scenario s = config_.scenario;
      s.estimator_name = name;
      const std::string folder = fmt::format("{}/turn_{}", o_.out, name);
      EnsureFolder(folder);
      const sim::RunResult result = RunTraced(s, folder + "/trace.csv");
      if (name == kPaper) paper_turn_ = result;  // for the paper's figures
      Replay(s, fmt::format("turn_{}", name), fmt::format("the test turn, the {} estimator", name),
             fmt::format("heliotrope simulate --estimator {} --out turn_{}", name, name), "");
    }
    const std::string turns = fmt::format(
        "heliotrope simulate --estimator E --out turn_E for E = {}", fmt::join(turns_, ", "));
    Figure("fig9", turns);
    Figure("fig10", turns);
    Figure("fig11", "heliotrope simulate --estimator paper --out turn_paper");
  }

  // The campaign figures, from DIR/campaign (a rerun report finishes or reuses it).
  void RunReportCampaign(long cases) {
    CampaignOptions c;
    c.config = o_.config;
    c.cases = o_.cases;
    c.threads = o_.threads;
    c.out = o_.out + "/campaign";
    c.resume = true;  // a report rerun into the same folder finishes or reuses its campaign
    c.finish_hint = "rerun the same report command to finish";
    fmt::print("report: the campaign\n");
    RunCampaign(c);
    const std::string campaign =
        fmt::format("heliotrope campaign --cases {} --out campaign", cases);
    for (const char* name :
         {"campaign_time", "campaign_fuel", "campaign_time_vs_alpha", "campaign_success"}) {
      Figure(name, campaign);
    }
    if (orbit_) Figure("campaign_time_vs_phase", campaign);
    campaign_command_ = campaign + args_;
  }

  // The campaign's cases as it recorded them (cases.csv and failures.csv).
  std::vector<campaign::CaseRecord> CampaignRecords(long cases) const {
    const std::string folder = o_.out + "/campaign";
    const std::string failures = folder + "/failures.csv";
    std::error_code error;
    return io::ReadFinishedCases(
               io::ReadRegularFile(folder + "/cases.csv"),
               fs::exists(failures, error) ? io::ReadRegularFile(failures) : std::string(),
               config_.campaign_seed, cases)
        .records;
  }

  // With an orbit, the orbit's pages (docs/report.md): each case's place in its orbit at the
  // start (campaign_phase.csv) and one turn through an eclipse. Without one, nothing.
  void WriteOrbitPages(const std::vector<campaign::CaseRecord>& records) {
    if (!orbit_) return;
    WritePhases(records);
    WriteEclipseTurn(records);
    WriteAlbedoOrbit();
  }

  // The campaign's worst case (campaign::Summarize's first that can be flown again: a case
  // whose scenario could not be made has no run to show), rerun alone with its trace and
  // its replay, in DIR/worst_case.
  void WriteWorstCase(const std::vector<campaign::CaseRecord>& records) {
    const campaign::CampaignSummary summary = campaign::Summarize(records);
    for (const campaign::CaseRecord& worst : summary.worst) {
      sim::Scenario s;
      try {
        s = campaign::MakeCase(config_.scenario, config_.dispersion, config_.campaign_seed,
                               worst.case_index);
        sim::ValidateScenario(s);
      } catch (const std::exception&) {
        continue;  // recorded as failed with why; nothing to fly
      }
      const long k = worst.case_index;
      fmt::print("report: the campaign's worst case, case {}\n", k);
      RerunCase(s, k, "worst_case", fmt::format("the campaign's worst case, case {}", k));
      worst_case_ = {{"case", k},
                     {"seed", config_.campaign_seed},
                     {"success", worst.success},
                     {"final_pointing_err_deg", worst.final_pointing_err_deg},
                     {"acquisition_time_s", io::ValueOrNull(worst.acquisition_time_s)}};
      return;
    }
    worst_case_ = nullptr;
  }

  // With albedo on a circular orbit, the central body's reflected light over one orbit
  // (docs/albedo.md, `heliotrope albedo-orbit`).
  void WriteAlbedoOrbit() {
    if (!config_.scenario.albedo.enabled || config_.scenario.orbit.eccentricity != 0.0) return;
    fmt::print("report: the reflected light over one orbit\n");
    WriteFileAtomically(o_.out + "/albedo_orbit.csv",
                        io::AlbedoOrbitCsv(study::StudyAlbedoOverOrbit(
                            config_.scenario, study::kAlbedoOrbitDefaultStepS, o_.threads)));
    Figure("albedo_orbit", "heliotrope albedo-orbit --out albedo_orbit.csv");
  }

  // campaign_phase.csv: each case's angle from orbit midnight at its start, by case (empty
  // for a case whose orbit cannot be made: the campaign recorded it as failed, with why).
  void WritePhases(std::vector<campaign::CaseRecord> records) {
    std::sort(records.begin(), records.end(),
              [](const auto& a, const auto& b) { return a.case_index < b.case_index; });
    std::string csv = "case,phase_from_midnight_deg\n";
    for (const campaign::CaseRecord& c : records) {
      std::string phase;
      try {
        phase = fmt::format(
            "{}", PhaseFromMidnightDeg(campaign::MakeCase(config_.scenario, config_.dispersion,
                                                          config_.campaign_seed, c.case_index)
                                           .orbit));
      } catch (const std::exception&) {
        // no phase to give: the campaign recorded this case as failed, with the reason
      }
      csv += fmt::format("{},{}\n", c.case_index, phase);
    }
    WriteFileAtomically(o_.out + "/campaign_phase.csv", csv);
  }

  // One turn through an eclipse: the campaign's case MedianEclipseCase chooses, rerun alone
  // with its trace.
  void WriteEclipseTurn(const std::vector<campaign::CaseRecord>& records) {
    const std::optional<campaign::CaseRecord> chosen = MedianEclipseCase(records);
    if (!chosen) {
      fmt::print("report: no case that starts in an eclipse succeeded: no turn through one\n");
      eclipse_turn_ = nullptr;
      return;
    }
    const long k = chosen->case_index;
    fmt::print("report: a turn through an eclipse, case {}\n", k);
    const sim::Scenario s =
        campaign::MakeCase(config_.scenario, config_.dispersion, config_.campaign_seed, k);
    const sim::RunResult rerun =
        RerunCase(s, k, "turn_eclipse", fmt::format("a turn through an eclipse, case {}", k));
    Figure("turn_eclipse", CaseCommand(k, "turn_eclipse"));
    eclipse_turn_ = {{"case", k},
                     {"seed", config_.campaign_seed},
                     {"chosen",
                      "the successful eclipse-at-start case with the median "
                      "acquisition time"},
                     {"eclipse_at_start", chosen->eclipse_at_start},
                     {"acquisition_time_s", *chosen->acquisition_time_s},
                     {"eclipse_s", chosen->eclipse_s},
                     {"rerun_acquisition_time_s", io::ValueOrNull(rerun.acquisition_time_s)},
                     {"sun_first_visible_s", io::ValueOrNull(rerun.sun_first_visible_s)}};
  }

  // The failure envelope (docs/envelope.md): each --sweep folder's sweep.csv and sweep.json
  // copied as envelope_N.csv and envelope_N.json, drawn against its keys.
  void WriteEnvelopes() {
    for (std::size_t i = 0; i < o_.sweeps.size(); ++i) {
      const std::string& dir = o_.sweeps[i];
      std::string csv, json;
      try {
        csv = io::ReadRegularFile(dir + "/sweep.csv");
        json = io::ReadRegularFile(dir + "/sweep.json");
      } catch (const io::FileError& e) {
        throw UsageError(fmt::format("--sweep {}: {} (a folder `heliotrope sweep` finished)",
                                     ShownPath(dir), e.what()));
      }
      const io::Json sweep = io::Json::parse(json);
      const std::string name = fmt::format("envelope_{}", i + 1);
      fmt::print("report: the failure envelope of {}\n", dir);
      WriteFileAtomically(fmt::format("{}/{}.csv", o_.out, name), csv);
      WriteFileAtomically(fmt::format("{}/{}.json", o_.out, name), json);
      figures_[name] = sweep.at("command").get<std::string>() + " --out " + dir;
      envelopes_.push_back({{"name", name}, {"sweep", dir}, {"keys", sweep.at("keys").size()}});
    }
  }

  // The paper's figures beside this run's (docs/report.md): the paper estimator's error map
  // and test turn, both made above, and the campaign's successes, from its summary.json.
  void ComparePaperFigures() {
    paper_figures_ = ErrorMapFigures(
        paper_map_, RadToDeg(config_.sensor.alpha_m),
        fmt::format("heliotrope errmap --estimator {0} --out errmap_{0}.csv{1}", kPaper, args_));
    for (PaperFigureRow& row :
         TurnFigures(paper_turn_,
                     fmt::format("heliotrope simulate --estimator {} --json{}", kPaper, args_)))
      paper_figures_.push_back(std::move(row));
    const std::string path = o_.out + "/campaign/summary.json";
    const io::Json all = io::Json::parse(io::ReadRegularFile(path)).at("all");
    paper_figures_.push_back(CampaignFigure(all.at("successes").get<long>(),
                                            all.at("trials").get<long>(),
                                            config_.scenario.estimator_name, campaign_command_));
  }

  const std::vector<PaperFigureRow>& paper_figures() const { return paper_figures_; }

  void WriteManifest(long cases) {
    io::Json parameters = io::Json::array();
    for (const io::ResolvedKey& key : config_.resolved)
      parameters.push_back({key.key, key.value, key.origin});
    io::Json manifest = {
        {"figures", figures_},
        {"parameters", parameters},
        {"command", fmt::format("heliotrope report --out {} --cases {}{}", o_.out, cases, args_)},
        {"estimators", {{"error_maps", error_maps_}, {"turns", turns_}}},
        {"paper_figures", PaperFiguresJson(paper_figures_)}};
    if (orbit_) manifest["eclipse_turn"] = eclipse_turn_;  // the default report's stays as it was
    if (!envelopes_.empty()) manifest["envelopes"] = envelopes_;  // only with --sweep
    manifest["replays"] = replays_;
    manifest["worst_case"] = worst_case_;
    WriteFileAtomically(o_.out + "/manifest.json", io::WriteJson(manifest) + "\n");
  }

 private:
  // The command that reruns the campaign's case k alone into `folder`.
  std::string CaseCommand(long k, const std::string& folder) const {
    return fmt::format("heliotrope simulate --case {} --seed {} --out {}", k, config_.campaign_seed,
                       folder);
  }

  // The campaign's case k (its scenario `s`) rerun alone into DIR/`folder`, with its trace
  // and its replay.
  sim::RunResult RerunCase(const sim::Scenario& s, long k, const std::string& folder,
                           const std::string& what) {
    EnsureFolder(o_.out + "/" + folder);
    const sim::RunResult result = RunTraced(s, o_.out + "/" + folder + "/trace.csv");
    Replay(s, folder, what, CaseCommand(k, folder),
           fmt::format(" --case {} --seed {}", k, config_.campaign_seed));
    return result;
  }

  // The replay page of the run in DIR/`folder` (its trace.csv), `simulate` the command that
  // made that trace and `case_args` the --case and --seed it was flown with.
  void Replay(const sim::Scenario& s, const std::string& folder, const std::string& what,
              const std::string& simulate, const std::string& case_args) {
    const std::string command =
        fmt::format("{0}{2} && heliotrope replay --trace {1}/trace.csv --out {1}/replay.html{3}{2}",
                    simulate, folder, args_, case_args);
    const std::size_t bytes =
        WriteReplay(s, fmt::format("{}/{}/trace.csv", o_.out, folder),
                    fmt::format("{}/{}/replay.html", o_.out, folder),
                    {.title = fmt::format("heliotrope replay: {}", what), .command = command});
    replays_.push_back({{"name", folder},
                        {"what", what},
                        {"page", folder + "/replay.html"},
                        {"bytes", bytes},
                        {"command", command}});
  }

  void Figure(const std::string& name, const std::string& command) {
    figures_[name] = command + args_;
  }

  const ReportOptions& o_;
  const io::Config& config_;
  const sensor::PyramidSensor sensor_;
  const std::string args_;  // the --config/--set/--estimator arguments every command repeats
  const bool orbit_ = config_.scenario.orbit.central_body != "none";  // the lunar pages
  const std::vector<std::string> error_maps_ = SingleReadingEstimatorNames();
  static constexpr const char* kPaper = "paper";                 // the paper's estimator
  const std::vector<std::string> turns_ = {kPaper, "tracking"};  // the paper's; the default
  io::Json figures_ = io::Json::object();
  std::vector<study::ErrorMapRow> paper_map_;  // the paper estimator's error map
  sim::RunResult paper_turn_;                  // the test turn with the paper's estimator
  std::string campaign_command_;
  std::vector<PaperFigureRow> paper_figures_;
  io::Json eclipse_turn_ = nullptr;         // manifest.json's "eclipse_turn", with an orbit
  io::Json envelopes_ = io::Json::array();  // manifest.json's "envelopes", with --sweep
  io::Json replays_ = io::Json::array();    // manifest.json's "replays": each run's page
  io::Json worst_case_ = nullptr;           // manifest.json's "worst_case"
};

// Before any work: each --sweep folder holds a finished sweep.
void CheckSweeps(const std::vector<std::string>& sweeps) {
  for (const std::string& dir : sweeps) {
    for (const char* file : {"sweep.csv", "sweep.json"}) {
      std::error_code error;
      if (fs::is_regular_file(fs::path(dir) / file, error)) continue;
      throw UsageError(
          fmt::format("--sweep {}: no {} there; give a folder that `heliotrope sweep` "
                      "finished (rerun it with --resume to finish it)",
                      ShownPath(dir), file));
    }
  }
}

void Run(const ReportOptions& o) {
  CheckSweeps(o.sweeps);
  const io::Config config = Load(o.config);
  const long cases = o.cases.value_or(config.cases);
  CheckCases(cases);  // before the studies, not after them
  const std::string fingerprint = io::CampaignFingerprint(config, cases, config.campaign_seed);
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
  Report report(o, config);
  report.WriteStudies();
  report.WriteTurns();
  report.RunReportCampaign(cases);
  const std::vector<campaign::CaseRecord> records = report.CampaignRecords(cases);
  report.WriteOrbitPages(records);
  report.WriteWorstCase(records);
  report.WriteEnvelopes();
  report.ComparePaperFigures();
  report.WriteManifest(cases);
  fmt::print("report: drawing the figures ({})\n", Shown({plot[0], plot[1], o.out}));
  Plot(plot, o.out);
  fmt::print("report: {}/report.html\n{}", o.out, PaperFiguresTable(report.paper_figures()));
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
  command
      ->add_option("--sweep", o->sweeps,
                   "A folder `heliotrope sweep` wrote: adds its failure envelope "
                   "(docs/envelope.md); repeatable")
      ->allow_extra_args(false);
  command->callback([o] { Run(*o); });
}

}  // namespace heliotrope::cli

// `heliotrope sweep`: the failure envelope (docs/envelope.md). One campaign per point of a
// grid of configuration keys, each point's configuration the base one plus `--set KEY=VALUE`
// for its values, every point with the same seed (common random numbers: case k of every
// point draws from (seed, k)). Each point's folder, DIR/points/<point>, is a campaign folder
// (campaign_run.h, io::CampaignStore), so --resume finishes a point as `campaign --resume`
// does; DIR/sweep.csv and DIR/sweep.json summarise the points.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "apps/heliotrope/campaign_report.h"
#include "apps/heliotrope/campaign_run.h"
#include "apps/heliotrope/common.h"
#include "apps/heliotrope/folder_lock.h"
#include "apps/heliotrope/process.h"
#include "apps/heliotrope/sweep_grid.h"
#include "heliotrope/campaign/summary.h"
#include "heliotrope/io/campaign_store.h"
#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/json.h"
#include "heliotrope/mpi/world.h"

namespace heliotrope::cli {
namespace {

struct SweepOptions {
  ConfigOptions config;
  std::vector<std::string> keys;
  std::optional<long> cases_given;  ///< --cases: required, checked after the configuration
  long cases = 0;                   ///< the cases of each point
  std::optional<std::uint64_t> seed;
  int threads = DefaultThreads();
  std::string out;
  bool resume = false;
};

struct Point {
  std::vector<std::string> values;  ///< one per axis
  std::string folder;               ///< "points/0003_..." under --out
  ConfigOptions options;            ///< the base options plus the point's --set
  io::Config config;
};

// sweep.csv's columns after the swept keys.
constexpr const char* kFigureColumns =
    "cases,successes,success_rate,wilson_low,wilson_high,acquisition_median_s,"
    "acquisition_p99_s,fuel_median_kg,fuel_p99_kg,internal_failures";

// The points' configurations, each checked as its --set would be; warnings the base
// configuration does not give are printed once.
std::vector<Point> MakePoints(const SweepOptions& o, const std::vector<SweepAxis>& axes,
                              const io::Config& base) {
  for (const SweepAxis& axis : axes) {
    if (o.config.estimator && axis.key == "estimator.name")
      throw UsageError(
          "--estimator and --key estimator.name=...: give the estimators in --key alone");
  }
  std::vector<Point> points;
  std::set<std::string> warned(base.warnings.begin(), base.warnings.end());
  const std::vector<std::vector<std::string>> grid = SweepPoints(axes);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    Point p{grid[i], "points/" + PointFolder(i, axes, grid[i]), o.config, {}};
    for (std::string& set : PointSets(axes, grid[i])) p.options.sets.push_back(std::move(set));
    std::vector<std::string> sets = p.options.sets;
    if (p.options.estimator) sets.push_back("estimator.name=" + *p.options.estimator);
    try {
      p.config = io::LoadConfig(p.options.config_path, sets);
    } catch (const io::ConfigError& error) {
      throw UsageError(error.what());
    }
    for (const std::string& warning : p.config.warnings) {
      if (warned.insert(warning).second && !IsSecondaryMpiRank())
        Note(fmt::format("heliotrope: warning: {}\n", warning));
    }
    points.push_back(std::move(p));
  }
  return points;
}

// Rank 0: the sweep's folder, locked, holding this sweep's definition (checked on --resume).
void PrepareSweepFolder(const SweepOptions& o, const std::string& definition,
                        std::optional<FolderLock>* lock) {
  EnsureFolder(o.out);
  lock->emplace(o.out, "sweep.lock");
  const std::string stamp = o.out + "/sweep.txt";
  io::RequireRegularOrMissing(stamp);
  std::error_code error;
  if (std::filesystem::exists(stamp, error)) {
    if (!o.resume) {
      throw UsageError(
          fmt::format("{} exists: add --resume to finish that sweep, or choose another --out",
                      ShownPath(stamp)));
    }
    if (io::ReadRegularFile(stamp) != definition) {
      throw UsageError(fmt::format(
          "--resume: the keys, values, configuration, cases or seed differ from those in {}; "
          "resume with the same options",
          ShownPath(stamp)));
    }
  }
  WriteFileAtomically(stamp, definition);
  KeepCreatedOutputs();  // from here on the folder holds a sweep that --resume finishes
  EnsureFolder(o.out + "/points");
}

// Rank 0 prepares the folder and tells the others whether to go on.
void PrepareOnRankZero(const SweepOptions& o, const std::string& definition,
                       const mpi::World& world, std::optional<FolderLock>* lock) {
  int status = 0;
  std::optional<UsageError> failure;
  if (world.rank() == 0) {
    try {
      PrepareSweepFolder(o, definition, lock);
    } catch (const UsageError& e) {
      status = 1;
      failure = e;
    }
  }
  std::vector<long> nothing;
  if (!world.Share(&status, &nothing)) {
    if (failure) throw *failure;
    throw ExitRequest{2};
  }
}

// One point's campaign: its folder prepared (a finished point is read back, a partial one
// resumed), its missing cases run; on rank 0 its summary.json written and its summary
// returned. Nothing when interrupted before the point is complete.
std::optional<campaign::CampaignSummary> RunPoint(const SweepOptions& o, const Point& p,
                                                  std::uint64_t seed, const mpi::World& world,
                                                  Progress* progress) {
  CampaignFolder folder{o.out + "/" + p.folder, o.resume, std::nullopt, nullptr};
  const std::vector<long> todo = PrepareCampaignFolder(
      io::CampaignFingerprint(p.config, o.cases, seed), seed, o.cases, world, &folder);
  io::CampaignStore& store = *folder.store;
  if (progress) progress->Already(store.loaded_cases(), store.loaded_successes());
  double simulated_s = 0.0;
  const auto start = std::chrono::steady_clock::now();
  if (!todo.empty()) {
    RunCampaignCases(p.config, seed, o.threads, world, todo, &store, progress, &simulated_s);
  }
  if (world.rank() != 0) return std::nullopt;
  store.Close();
  if (static_cast<long>(store.records().size()) < o.cases) return std::nullopt;
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const CampaignRun run{
      o.cases, seed,        o.threads * world.size(), static_cast<long>(todo.size()),
      wall_s,  simulated_s, RerunSuffix(p.options)};
  campaign::CampaignSummary summary = campaign::Summarize(store.records());
  std::error_code error;  // a point finished earlier keeps its summary.json (and its timing)
  if (!todo.empty() || !std::filesystem::exists(store.summary_json(), error))
    WriteFileAtomically(store.summary_json(), SummaryJson(summary, run));
  return summary;
}

// Every point in turn, one progress bar over all their cases. Returns the summaries (rank 0;
// fewer than the points when interrupted). The ranks agree after each point on going on.
std::vector<campaign::CampaignSummary> RunPoints(const SweepOptions& o,
                                                 const std::vector<Point>& points,
                                                 std::uint64_t seed, const mpi::World& world) {
  std::vector<campaign::CampaignSummary> summaries;
  std::optional<Progress> progress;
  if (world.rank() == 0) progress.emplace(static_cast<long>(points.size()) * o.cases);
  for (const Point& p : points) {
    std::optional<campaign::CampaignSummary> s =
        RunPoint(o, p, seed, world, progress ? &*progress : nullptr);
    int status = world.rank() == 0 && !s ? 1 : 0;
    std::vector<long> nothing;
    if (!world.Share(&status, &nothing)) break;
    if (s) summaries.push_back(std::move(*s));
  }
  return summaries;
}

// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// A distribution's figure, empty when it has no values (no successful case).
std::string Figure(const stats::Distribution& d, double value) {
  return d.count > 0 ? fmt::format("{}", value) : std::string();
}

std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<Point>& points,
                     const std::vector<campaign::CampaignSummary>& summaries) {
  std::string csv;
  for (const SweepAxis& axis : axes) csv += CsvField(axis.key) + ",";
  csv += std::string(kFigureColumns) + "\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (const std::string& value : points[i].values) csv += CsvField(value) + ",";
    const campaign::Group& g = summaries[i].all;
    csv += fmt::format(
        "{},{},{},{},{},{},{},{},{},{}\n", g.success.trials, g.success.successes, g.success.rate,
        g.success.low, g.success.high, Figure(g.acquisition_time_s, g.acquisition_time_s.median),
        Figure(g.acquisition_time_s, g.acquisition_time_s.p99), Figure(g.fuel_kg, g.fuel_kg.median),
        Figure(g.fuel_kg, g.fuel_kg.p99), summaries[i].internal_failures);
  }
  return csv;
}

io::Json OrNull(const stats::Distribution& d, double value) {
  return d.count > 0 ? io::Json(value) : io::Json(nullptr);
}

std::string SweepJson(const SweepOptions& o, const std::vector<SweepAxis>& axes,
                      const std::vector<Point>& points,
                      const std::vector<campaign::CampaignSummary>& summaries, std::uint64_t seed,
                      const std::string& command) {
  io::Json keys = io::Json::array();
  for (const SweepAxis& axis : axes)
    keys.push_back({{"key", axis.key}, {"spec", axis.spec}, {"values", axis.values}});
  io::Json rows = io::Json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const campaign::Group& g = summaries[i].all;
    io::Json values = io::Json::object();
    for (std::size_t k = 0; k < axes.size(); ++k) values[axes[k].key] = points[i].values[k];
    rows.push_back(
        {{"folder", points[i].folder},
         {"values", values},
         {"command", fmt::format("heliotrope campaign --cases {} --seed {}{}", o.cases, seed,
                                 RerunSuffix(points[i].options))},
         {"cases", g.success.trials},
         {"successes", g.success.successes},
         {"success_rate", g.success.rate},
         {"wilson95", {g.success.low, g.success.high}},
         {"acquisition_median_s", OrNull(g.acquisition_time_s, g.acquisition_time_s.median)},
         {"acquisition_p99_s", OrNull(g.acquisition_time_s, g.acquisition_time_s.p99)},
         {"fuel_median_kg", OrNull(g.fuel_kg, g.fuel_kg.median)},
         {"fuel_p99_kg", OrNull(g.fuel_kg, g.fuel_kg.p99)},
         {"internal_failures", summaries[i].internal_failures}});
  }
  const io::Json sweep = {
      {"command", command}, {"cases", o.cases}, {"seed", seed}, {"keys", keys}, {"points", rows}};
  return io::WriteJson(sweep) + "\n";
}

// The table printed at the end: one line per point.
void PrintTable(const std::vector<SweepAxis>& axes, const std::vector<Point>& points,
                const std::vector<campaign::CampaignSummary>& summaries) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::string where;
    for (std::size_t k = 0; k < axes.size(); ++k)
      where += fmt::format("{}{}={}", k == 0 ? "" : " ", axes[k].key, points[i].values[k]);
    const stats::Proportion& s = summaries[i].all.success;
    fmt::print("{}: {}/{} successes, {:.2f}% (Wilson 95%: {:.2f}-{:.2f}%)\n", where, s.successes,
               s.trials, 100.0 * s.rate, 100.0 * s.low, 100.0 * s.high);
  }
}

std::string SweepCommand(const SweepOptions& o, std::uint64_t seed) {
  std::string command = "heliotrope sweep";
  for (const std::string& key : o.keys) command += fmt::format(" --key '{}'", key);
  return command + fmt::format(" --cases {} --seed {}{}", o.cases, seed, RerunSuffix(o.config));
}

void RunSweep(const SweepOptions& o);

// The configuration is read first (its errors come first, as for every command), then the
// grid and the required options.
void CheckAndRunSweep(SweepOptions o) {
  if (o.keys.empty() || !o.cases_given || o.out.empty()) {
    Load(o.config);
    if (o.keys.empty()) ParseSweepGrid(o.keys);  // "--key is required: ..."
    if (!o.cases_given) throw UsageError("--cases is required: the cases of each point");
    throw UsageError("--out is required: the sweep's folder");
  }
  o.cases = *o.cases_given;
  RunSweep(o);
}

void RunSweep(const SweepOptions& o) {
  const WatchInterrupts watch;  // from the start: a signal now still ends the run cleanly
  const std::unique_ptr<mpi::World> world = StartWorld();
  std::vector<SweepAxis> axes;
  try {
    axes = ParseSweepGrid(o.keys);
  } catch (const SweepError& error) {
    throw UsageError(error.what());
  }
  const io::Config base = Load(o.config);
  const std::uint64_t seed = o.seed.value_or(base.campaign_seed);
  const std::vector<Point> points = MakePoints(o, axes, base);
  std::optional<FolderLock> lock;
  PrepareOnRankZero(o, SweepDefinition(axes) + "\n" + io::CampaignFingerprint(base, o.cases, seed),
                    *world, &lock);
  const std::vector<campaign::CampaignSummary> summaries = RunPoints(o, points, seed, *world);
  if (world->rank() != 0) return;
  if (summaries.size() < points.size()) {
    Note(
        fmt::format("interrupted: {} of {} points are complete in {}; rerun with --resume to "
                    "finish\n",
                    summaries.size(), points.size(), io::OneLine(o.out)));
    throw ExitRequest{130};
  }
  WriteFileAtomically(o.out + "/sweep.csv", SweepCsv(axes, points, summaries));
  WriteFileAtomically(o.out + "/sweep.json",
                      SweepJson(o, axes, points, summaries, seed, SweepCommand(o, seed)));
  PrintTable(axes, points, summaries);
  fmt::print("wrote {}/sweep.csv and {}/sweep.json ({} points of {} cases)\n", o.out, o.out,
             points.size(), o.cases);
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sweep",
      "The failure envelope (docs/envelope.md): one campaign per point of a grid of keys, "
      "all with the same seed");
  auto o = std::make_shared<SweepOptions>();
  AddConfigOptions(*command, o->config);
  command
      ->add_option("--key", o->keys,
                   fmt::format("A swept key: KEY=START:STOP:STEP (START + i*STEP up to STOP, "
                               "at most {} values) or KEY=v1,v2,...; repeat for a grid (at most "
                               "{} points)",
                               kMaxAxisPoints, kMaxSweepPoints))
      ->allow_extra_args(false);
  command->add_option("--cases", o->cases_given, "Cases per point (required)")
      ->check(IntegerIn(1, io::kMaxCases));
  command->add_option("--seed", o->seed, "The seed of every point (default: campaign.seed, 1)")
      ->check(IntegerIn(0, io::kMaxSeed));
  AddThreadsOption(*command, o->threads);
  AddEstimatorOption(*command, o->config);
  command->add_option("--out", o->out, "Folder for sweep.csv, sweep.json and points/ (required)");
  command->add_flag("--resume", o->resume,
                    "Finish an interrupted sweep in --out: finished points are kept, a partial "
                    "one is finished");
  command->callback([o] {
    try {
      CheckAndRunSweep(*o);
    } catch (const SweepError& error) {
      throw UsageError(error.what());
    }
  });
}

}  // namespace heliotrope::cli

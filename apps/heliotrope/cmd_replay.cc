// `heliotrope replay --trace DIR/trace.csv --out FILE.html`: the run's 3-D replay, one
// self-contained page that opens offline (docs/report.md, "The replay").

#include <fmt/format.h>

#include <optional>
#include <string>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/replay.h"

namespace heliotrope::cli {
namespace {

struct ReplayOptions {
  ConfigOptions config;
  CaseOptions run;
  std::optional<std::string> trace, out;
  long frames = kReplayFrames;
};

void Run(const ReplayOptions& o) {
  const io::Config config = Load(o.config);
  const sim::Scenario scenario = ScenarioOf(config, o.run);
  if (!o.trace) throw UsageError("--trace is required: the run's trace.csv (simulate --out DIR)");
  if (!o.out) throw UsageError("--out is required: the page to write, FILE.html");
  const std::string &trace = *o.trace, &out = *o.out;
  CheckOutputFile(out);
  std::string command = fmt::format("heliotrope replay --trace {} --out {}", trace, out);
  if (o.run.case_index) command += fmt::format(" --case {}", *o.run.case_index);
  if (o.run.seed) command += fmt::format(" --seed {}", *o.run.seed);
  if (o.frames != kReplayFrames) command += fmt::format(" --frames {}", o.frames);
  command += RerunSuffix(o.config);
  const std::size_t bytes = WriteReplay(
      scenario, trace, out,
      {.title = fmt::format("heliotrope replay: {}", trace), .command = command}, o.frames);
  fmt::print("wrote {} ({:.0f} kB)\n", out, static_cast<double>(bytes) / 1000.0);
}

}  // namespace

void AddReplayCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "replay",
      "A run's 3-D replay: one HTML page that opens offline, from the trace.csv that "
      "`simulate --out` wrote (docs/report.md)");
  auto o = std::make_shared<ReplayOptions>();
  AddConfigOptions(*command, o->config);
  AddEstimatorOption(*command, o->config);
  command->add_option("--trace", o->trace, "The run's trace.csv (simulate --out DIR); required");
  command->add_option("--out", o->out, "The page to write (FILE.html); required");
  command
      ->add_option("--frames", o->frames,
                   fmt::format("Most frames for the scene (default {}); the plots keep every row",
                               kReplayFrames))
      ->check(IntegerIn(kReplayMinFrames, kReplayMaxFrames));
  AddCaseOptions(*command, o->run, "for a trace of `simulate --case K` (its geometry)");
  command->footer(
      "The spacecraft's geometry (sensor, thrusters, target) comes from the configuration: "
      "give the run's own --config, --set and --case.");
  command->callback([o] { Run(*o); });
}

}  // namespace heliotrope::cli

// `heliotrope plant` and `heliotrope fsw`: the simulation split across a socket for a bench
// (docs/hil.md). The plant runs the spacecraft, its environment, sensors and thrusters and
// listens; the flight software (ours here, or a team's own) connects and answers each
// cycle's telemetry with the cycle's command.

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/hil_link.h"
#include "apps/heliotrope/process.h"
#include "apps/heliotrope/summaries.h"
#include "heliotrope/io/json.h"
#include "heliotrope/io/run_json.h"
#include "heliotrope/sim/run.h"

namespace heliotrope::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The largest --speed and --timeout.
constexpr double kMaxSpeed = 1e4;
constexpr double kMaxTimeoutS = 86400.0;

struct PlantOptions {
  ConfigOptions config;
  CaseOptions run;
  std::optional<std::string> listen;
  std::string mode = "lockstep";
  std::optional<double> speed;
  double timeout_s = 10.0;
  std::optional<double> deadline_ms;
  std::optional<std::string> out;
  bool json = false;
};

struct FswOptions {
  ConfigOptions config;
  CaseOptions run;
  std::optional<std::string> connect;
  double timeout_s = 10.0;
  bool json = false;
};

CLI::Validator PositiveUpTo(double most) {
  return CLI::Validator(
      [most](std::string& text) -> std::string {
        std::size_t used = 0;
        double value = 0.0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || !(value > 0.0 && value <= most))
          return fmt::format("'{}' is not allowed: a number > 0 and <= {}", text, most);
        return "";
      },
      fmt::format("(0, {}]", most));
}

void AddTimeoutOption(CLI::App& command, double& timeout_s, std::string_view what) {
  command.add_option("--timeout", timeout_s, fmt::format("[s] {} (default 10)", what))
      ->check(PositiveUpTo(kMaxTimeoutS));
}

void RunPlant(const PlantOptions& options) {
  const io::Config config = Load(options.config);
  const sim::Scenario scenario = ScenarioOf(config, options.run);
  // (Checked after the configuration, so that its errors come first, as in every command.)
  if (!options.listen) throw UsageError("--listen is required: HOST:PORT, e.g. 127.0.0.1:5000");
  const sockaddr_in listen = EndpointOption("--listen", *options.listen);
  PlantLinkOptions link_options;
  link_options.mode = options.mode == "realtime" ? PlantMode::kRealtime : PlantMode::kLockstep;
  if (options.speed && link_options.mode != PlantMode::kRealtime)
    throw UsageError("--speed goes with --mode realtime");
  link_options.speed = options.speed.value_or(1.0);
  link_options.timeout_s = options.timeout_s;
  // [s] a cycle as the wall clock runs it; by default a command is due within half of it.
  const double cycle_wall_s = scenario.control.period_s / link_options.speed;
  link_options.deadline_s = options.deadline_ms ? *options.deadline_ms / 1e3 : 0.5 * cycle_wall_s;
  if (options.deadline_ms && link_options.mode != PlantMode::kRealtime)
    throw UsageError("--deadline-ms goes with --mode realtime");
  if (link_options.deadline_s > cycle_wall_s) {
    throw UsageError(fmt::format(
        "--deadline-ms {} is not allowed: at most the cycle's wall-clock time, {} ms (the "
        "control period over --speed); a later deadline would delay every cycle after it",
        *options.deadline_ms, cycle_wall_s * 1e3));
  }
  const auto model = sim::BuildSpacecraftModel(scenario);
  const WatchInterrupts watch;
  UdpPlantLink link(model, listen, link_options);  // before any output: a port in use stops here
  if (options.out) EnsureFolder(*options.out);
  std::optional<TraceFile> trace;
  if (options.out) trace.emplace(*options.out + "/trace.csv");
  Note(fmt::format("plant: listening on {} ({}{}); waiting for the flight software\n",
                   EndpointText(link.local()), options.mode,
                   link_options.mode == PlantMode::kRealtime
                       ? fmt::format(", speed {}, deadline {} ms", link_options.speed,
                                     link_options.deadline_s * 1e3)
                       : std::string()));
  const hil::FlightLinkStage stage(&link);
  std::function<void(const sim::TraceRow&)> on_row;
  if (trace) on_row = [&trace](const sim::TraceRow& row) { trace->Add(row); };
  sim::SimulationRun run(model, on_row, hil::PlantStages(stage));
  std::string stopped;
  bool interrupted = false;
  try {
    link.AwaitFlightSoftware();
    while (run.Step()) {
      if (Interrupted()) throw LinkStopped("interrupted", true);
    }
  } catch (const LinkStopped& e) {
    stopped = e.what();
    interrupted = e.interrupted();
  }
  link.Finish(stopped.empty());
  if (trace) trace->Commit();
  const sim::RunResult result = run.Result();
  io::Json report = link.Report();
  report["completed"] = stopped.empty();
  report["stopped"] = stopped.empty() ? io::Json(nullptr) : io::Json(stopped);
  if (options.json) {
    io::Json summary = io::RunSummaryJson(scenario, result);
    summary["link"] = report;
    fmt::print("{}\n", io::WriteJson(summary));
  } else {
    PrintRun(config, result, report["wall_s"].get<double>());
    fmt::print("link: {} commands applied, {} missed at the deadline, {} packets rejected\n",
               report["commands_applied"].get<long>(), report["deadline_misses"].get<long>(),
               link.rejected_total());
    if (options.out) fmt::print("wrote {}/trace.csv\n", *options.out);
  }
  if (!stopped.empty()) {
    Note(fmt::format("heliotrope plant: stopped at t = {} s: {}{}\n",
                     static_cast<double>(run.state().t_ns) / 1e9, stopped,
                     options.out
                         ? fmt::format("; {}/trace.csv holds the cycles flown", *options.out)
                         : std::string()));
    throw ExitRequest{interrupted ? 130 : 1};
  }
}

// The flight software's end: the hello until the plant's first telemetry, then one command
// per telemetry, until the plant's last packet. Its figures, as JSON.
io::Json FlyFlightSoftware(const FswOptions& options, const sockaddr_in& plant,
                           std::shared_ptr<const sim::SpacecraftModel> model) {
  hil::FlightSoftware software(std::move(model));
  UdpSocket socket;
  socket.Connect(plant);
  hil::Command hello;
  hello.cycle = kHelloCycle;
  const auto hello_packet = hil::EncodeCommand(hello, 0);
  std::uint16_t sequence = 1;
  SequenceCheck sequences;
  RejectCounts rejected;
  long answered = 0;
  std::optional<std::uint32_t> last_cycle;
  std::vector<std::uint8_t> buffer;
  std::string stopped;
  bool interrupted = false, finished = false, plant_stopped = false;
  const auto timeout =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.timeout_s));
  const auto hello_every = std::chrono::milliseconds(200);
  const Clock::time_point start = Clock::now();
  Clock::time_point heard = start;  // the last packet from the plant (the start: none yet)
  bool connected = false;
  try {
    socket.Send(hello_packet.data(), hello_packet.size());
    while (!finished) {
      const Clock::time_point now = Clock::now();
      if (now - heard > timeout) {
        throw LinkStopped(
            connected ? fmt::format("no telemetry from the plant at {} within {} s (--timeout): "
                                    "it stopped or the link is lost",
                                    EndpointText(plant), options.timeout_s)
                      : fmt::format("no plant answered at {} within {} s (--timeout): none "
                                    "listens there (start `heliotrope plant --listen {}` first), "
                                    "or it serves another flight software",
                                    EndpointText(plant), options.timeout_s, EndpointText(plant)),
            false);
      }
      sockaddr_in from{};
      if (!socket.Receive(
              connected ? heard + timeout : std::min(heard + timeout, now + hello_every), &buffer,
              &from)) {
        if (!connected) socket.Send(hello_packet.data(), hello_packet.size());
        continue;
      }
      const hil::Decoded<hil::Telemetry> got = hil::DecodeTelemetry(buffer);
      if (got.fault != hil::PacketFault::kNone) {
        ++rejected.fault[static_cast<std::size_t>(got.fault)];
        continue;
      }
      if (!rejected.InSequence(sequences.See(got.sequence))) continue;
      connected = true;
      heard = Clock::now();
      if ((got.payload.status & hil::kStatusLast) != 0) {
        finished = true;
        plant_stopped = (got.payload.status & hil::kStatusStopped) != 0;
      } else if (last_cycle && got.payload.cycle <= *last_cycle) {
        ++rejected.old;
      } else {
        const auto packet = hil::EncodeCommand(software.Step(got.payload), sequence);
        sequence = static_cast<std::uint16_t>((sequence + 1) % hil::kSequenceModulus);
        socket.Send(packet.data(), packet.size());
        last_cycle = got.payload.cycle;
        ++answered;
      }
    }
  } catch (const LinkStopped& e) {
    stopped = e.what();
    interrupted = e.interrupted();
  }
  return {{"plant", EndpointText(plant)},
          {"commands_sent", answered},
          {"rejected", rejected.ToJson()},
          {"rejected_total", rejected.Total()},
          {"completed", finished && !plant_stopped},
          {"plant_stopped", plant_stopped},
          {"stopped", stopped.empty() ? io::Json(nullptr) : io::Json(stopped)},
          {"interrupted", interrupted},
          {"wall_s", std::chrono::duration<double>(Clock::now() - start).count()}};
}

void RunFsw(const FswOptions& options) {
  const io::Config config = Load(options.config);
  if (!options.connect) throw UsageError("--connect is required: the plant's HOST:PORT");
  const sockaddr_in plant = EndpointOption("--connect", *options.connect);
  if (plant.sin_port == 0) throw UsageError("--connect needs the plant's port (not 0)");
  const WatchInterrupts watch;
  const io::Json report =
      FlyFlightSoftware(options, plant, sim::BuildSpacecraftModel(ScenarioOf(config, options.run)));
  if (options.json) {
    fmt::print("{}\n", io::WriteJson(report));
  } else {
    fmt::print("flight software: {} commands sent to the plant at {}, {} packets rejected; {}\n",
               report["commands_sent"].get<long>(), EndpointText(plant),
               report["rejected_total"].get<long>(),
               report["completed"].get<bool>()       ? "the run is over"
               : report["plant_stopped"].get<bool>() ? "the plant stopped the run"
                                                     : "stopped");
  }
  if (report["plant_stopped"].get<bool>()) {
    Note("heliotrope fsw: the plant stopped the run before its end (see its message)\n");
    throw ExitRequest{1};
  }
  if (!report["completed"].get<bool>()) {
    Note(fmt::format("heliotrope fsw: {}\n", report["stopped"].get<std::string>()));
    throw ExitRequest{report["interrupted"].get<bool>() ? 130 : 1};
  }
}

}  // namespace

void AddPlantCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "plant",
      "The spacecraft, its environment, sensors and thrusters for a bench: sends each cycle's "
      "telemetry to a flight software over UDP and applies its command (docs/hil.md)");
  auto options = std::make_shared<PlantOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--listen", options->listen,
                      "HOST:PORT to listen on (port 0: any free one); required");
  command
      ->add_option("--mode", options->mode,
                   "lockstep: wait for each command; realtime: pace the cycles at the wall "
                   "clock and use the command that came by the deadline")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  command
      ->add_option("--speed", options->speed,
                   "realtime: simulated seconds per wall-clock second (default 1)")
      ->check(PositiveUpTo(kMaxSpeed));
  command
      ->add_option("--deadline-ms", options->deadline_ms,
                   "realtime: [ms] a command later than this after its telemetry is missed "
                   "(default: half the cycle at --speed)")
      ->check(PositiveUpTo(kMaxTimeoutS * 1e3));
  AddTimeoutOption(*command, options->timeout_s,
                   "the longest wait for the flight software to connect and, in lockstep, for "
                   "each command");
  AddCaseOptions(*command, options->run,
                 "instead of the test turn (give the flight software the same)");
  command->add_option("--out", options->out, "Folder for trace.csv (one row per control cycle)");
  command->add_flag("--json", options->json,
                    "Print simulate --json's summary, with the link's figures under \"link\"");
  AddEstimatorOption(*command, options->config);
  command->callback([options] { RunPlant(*options); });
}

void AddFswCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "fsw",
      "The estimator, guidance, controller and fault management as an external flight "
      "software: connects to `heliotrope plant` over UDP and commands each cycle (docs/hil.md)");
  auto options = std::make_shared<FswOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--connect", options->connect, "The plant's HOST:PORT; required");
  AddTimeoutOption(*command, options->timeout_s,
                   "the longest wait for the plant to answer and for each telemetry packet");
  AddCaseOptions(*command, options->run, "as the plant flies it (the same --case and --seed)");
  command->add_flag("--json", options->json, "Print the link's figures as one JSON object");
  AddEstimatorOption(*command, options->config);
  command->callback([options] { RunFsw(*options); });
}

}  // namespace heliotrope::cli

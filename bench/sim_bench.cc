// Simulated seconds per CPU second of the default test turn (`heliotrope simulate`), trace
// off, on one core: flown to the time limit (3600 s) and to success, in process (no start-up,
// no output). The clock is the thread's CPU time (Google Benchmark's default, no
// UseRealTime()): the run is single-threaded, so on an idle core CPU and wall time agree, and on
// a shared machine CPU time leaves out the time spent waiting for a core. Whole-process wall
// times, and the comparison with NASA 42, are in docs/performance.md.
//
// BM_TestTurnTo3600sSplit flies the same run split as on a bench (heliotrope/hil/split.h): the
// plant's stages and the flight software's, every cycle's telemetry and command encoded and
// decoded, with no socket between them: what the packets cost.

#include <benchmark/benchmark.h>

#include "heliotrope/hil/split.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope {
namespace {

sim::Scenario TestTurn() {
  sim::Scenario s;
  s.q_NB = sim::AttitudeFromSunAngles(DegToRad(85.0), DegToRad(30.0), s.sensor_mount.R_BS, s.sun_N);
  s.w_NB_B = Eigen::Vector3d(DegToRad(0.05), DegToRad(-0.03), DegToRad(0.02));
  return s;
}

void Run(benchmark::State& state, const sim::Scenario& scenario) {
  double simulated_s = 0.0;
  for (auto _ : state) {
    const sim::RunResult r = sim::RunSimulation(scenario);
    simulated_s += r.sim_time_s;
    benchmark::DoNotOptimize(r.fuel_kg);
  }
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}

void BM_TestTurnTo3600s(benchmark::State& state) {
  sim::Scenario s = TestTurn();
  s.stop_at_success = false;
  Run(state, s);
}
BENCHMARK(BM_TestTurnTo3600s)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_TestTurnTo3600sSplit(benchmark::State& state) {
  sim::Scenario s = TestTurn();
  s.stop_at_success = false;
  const auto model = sim::BuildSpacecraftModel(s);
  double simulated_s = 0.0;
  for (auto _ : state) {
    hil::InProcessLink link(model);
    const hil::FlightLinkStage stage(&link);
    sim::SimulationRun run(model, {}, hil::PlantStages(stage));
    while (run.Step()) {
    }
    const sim::RunResult r = run.Result();
    simulated_s += r.sim_time_s;
    benchmark::DoNotOptimize(r.fuel_kg);
  }
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TestTurnTo3600sSplit)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_TestTurnToSuccess(benchmark::State& state) { Run(state, TestTurn()); }
BENCHMARK(BM_TestTurnToSuccess)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace heliotrope

BENCHMARK_MAIN();

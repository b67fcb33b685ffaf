// Campaigns of 10,000 dispersed cases on 1 and 2 threads: wall time, cases per second and
// simulated seconds per wall second (the ratio of the thread counts is the thread scaling).
// - DefaultCampaign: the default configuration (the paper's world: a fixed, never-hidden Sun),
//   the default scenario's estimator, which the label names.
// - LunarCampaign: scenarios/lunar_orbit.toml as `heliotrope campaign --config` reads it (the
//   orbit, the ephemeris and the eclipses in every control cycle; its cases disperse the orbit
//   phase and the epoch).
// Both run in the same program, so their simulated seconds per wall second compare like for
// like (docs/performance.md).

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "heliotrope/campaign/runner.h"
#include "heliotrope/io/config.h"

#ifndef HELIOTROPE_SCENARIOS_DIR
#define HELIOTROPE_SCENARIOS_DIR "scenarios"
#endif

namespace heliotrope {
namespace {

constexpr long kCases = 10000;

void RunCampaign(benchmark::State& state, const sim::Scenario& base,
                 const campaign::DispersionParams& dispersion, std::uint64_t seed) {
  std::vector<long> cases(kCases);
  for (long k = 0; k < kCases; ++k) cases[static_cast<std::size_t>(k)] = k;
  double simulated_s = 0.0, runs = 0.0;
  for (auto _ : state) {
    campaign::RunCases(base, dispersion, seed, cases, static_cast<int>(state.range(0)),
                       [&](const campaign::CaseRecord& r) { simulated_s += r.sim_time_s; });
    runs += 1.0;
  }
  state.SetLabel("estimator " + base.estimator_name);
  state.counters["cases_per_s"] =
      benchmark::Counter(static_cast<double>(kCases) * runs, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}

void BM_DefaultCampaign(benchmark::State& state) {
  RunCampaign(state, sim::Scenario{}, campaign::DispersionParams{}, 1);
}

void BM_LunarCampaign(benchmark::State& state) {
  static const io::Config config =
      io::LoadConfig(std::string(HELIOTROPE_SCENARIOS_DIR) + "/lunar_orbit.toml", {});
  RunCampaign(state, config.scenario, config.dispersion, config.campaign_seed);
}

// The same without the Moon's and the Earth's reflected light (the scenario's dark threshold
// kept): what albedo costs, like for like in one run of this program (docs/albedo.md).
void BM_LunarCampaignWithoutAlbedo(benchmark::State& state) {
  static const io::Config config = io::LoadConfig(
      std::string(HELIOTROPE_SCENARIOS_DIR) + "/lunar_orbit.toml", {"albedo.enabled=false"});
  RunCampaign(state, config.scenario, config.dispersion, config.campaign_seed);
}

// 1 and 2 threads, one campaign per repetition, three repetitions.
void CampaignRuns(benchmark::internal::Benchmark* b) {
  b->Arg(1)
      ->Arg(2)
      ->Unit(benchmark::kSecond)
      ->UseRealTime()
      ->Iterations(1)
      ->Repetitions(3)
      ->ReportAggregatesOnly(true);
}
BENCHMARK(BM_DefaultCampaign)->Apply(CampaignRuns);
BENCHMARK(BM_LunarCampaign)->Apply(CampaignRuns);
BENCHMARK(BM_LunarCampaignWithoutAlbedo)->Apply(CampaignRuns);

}  // namespace
}  // namespace heliotrope

BENCHMARK_MAIN();

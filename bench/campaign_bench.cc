// The default 10,000-case campaign (dispersions on, the default scenario's estimator, which
// the benchmark's label names) on 1 and 2 threads: wall time, cases per second and simulated
// seconds per wall second; the ratio of the two is the thread scaling.

#include <benchmark/benchmark.h>

#include <vector>

#include "heliotrope/campaign/runner.h"

namespace heliotrope {
namespace {

void BM_DefaultCampaign(benchmark::State& state) {
  const sim::Scenario base;
  const campaign::DispersionParams dispersion;
  std::vector<long> cases(10000);
  for (long k = 0; k < 10000; ++k) cases[static_cast<std::size_t>(k)] = k;
  double simulated_s = 0.0, runs = 0.0;
  for (auto _ : state) {
    campaign::RunCases(base, dispersion, 1, cases, static_cast<int>(state.range(0)),
                       [&](const campaign::CaseRecord& r) { simulated_s += r.sim_time_s; });
    runs += 1.0;
  }
  state.SetLabel("estimator " + base.estimator_name);
  state.counters["cases_per_s"] = benchmark::Counter(10000.0 * runs, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DefaultCampaign)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace heliotrope

BENCHMARK_MAIN();

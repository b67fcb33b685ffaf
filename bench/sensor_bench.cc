// ns per call of the sensor model and the paper's estimator, and the wall time of the
// error map on the 0.01° × 0.01° grid (1.08·10⁸ points) with 1 and 2 threads.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/study/error_map.h"

namespace heliotrope {
namespace {

// Directions uniform over the field of view (α < 90°), or over one band of α.
std::vector<Eigen::Vector3d> Directions(double alpha_lo_deg, double alpha_hi_deg) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> cos_alpha(std::cos(DegToRad(alpha_hi_deg)),
                                                   std::cos(DegToRad(alpha_lo_deg)));
  std::uniform_real_distribution<double> phi(0.0, kTwoPi);
  std::vector<Eigen::Vector3d> out(4096);
  for (auto& s : out) s = SunFromAngles(std::acos(cos_alpha(rng)), phi(rng));
  return out;
}

void BM_MeasureCurrents(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const auto dirs = Directions(0.0, 90.0);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sensor::MeasureCurrents(sensor, dirs[k++ & 4095]));
  }
}
BENCHMARK(BM_MeasureCurrents);

void BM_PaperEstimate(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::PaperEstimator estimator(sensor);
  const auto dirs =
      Directions(static_cast<double>(state.range(0)), static_cast<double>(state.range(1)));
  std::vector<sensor::Currents> currents;
  for (const auto& s : dirs) currents.push_back(sensor::MeasureCurrents(sensor, s));
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimator.Estimate(currents[k++ & 4095]));
  }
}
// The whole field of view, then the bands 0-α_gr (2-4 faces, exact) and α_gr-90° (1-3).
BENCHMARK(BM_PaperEstimate)->Args({0, 90})->Args({0, 60})->Args({60, 90});

// Every estimator by name, over the field of view and its bands.
void BM_Estimator(benchmark::State& state, const char* name) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const auto estimator = estimation::MakeEstimator(name, sensor);
  const auto dirs =
      Directions(static_cast<double>(state.range(0)), static_cast<double>(state.range(1)));
  std::vector<sensor::Currents> currents;
  for (const auto& s : dirs) currents.push_back(sensor::MeasureCurrents(sensor, s));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(estimator->Estimate(currents[k++ & 4095]));
}
BENCHMARK_CAPTURE(BM_Estimator, model, "model")->Args({0, 90})->Args({0, 60})->Args({60, 90});
BENCHMARK_CAPTURE(BM_Estimator, wls, "wls")->Args({0, 90});

void BM_ErrorMapFineGrid(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::PaperEstimator estimator(sensor);
  const study::ErrorMapGrid grid{
      .alpha_min_deg = 60.0, .alpha_max_deg = 90.0, .alpha_step_deg = 0.01, .phi_step_deg = 0.01};
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        study::ComputeErrorMap(sensor, estimator, grid, static_cast<int>(state.range(0))));
  }
  state.counters["points_per_s"] = benchmark::Counter(
      1.08e8 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ErrorMapFineGrid)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace heliotrope

BENCHMARK_MAIN();

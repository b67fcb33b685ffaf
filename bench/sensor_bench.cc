// ns per call of the sensor model, of the default estimator (the scenario's, which `simulate`
// and `campaign` run) and of every estimator by name, of one TrackingEstimator::Update along
// a turn, and the wall time of the error map on the 0.01° × 0.01° grid (1.08·10⁸ points)
// with 1 and 2 threads.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/estimation/tracking_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sensor/sensor_errors.h"
#include "heliotrope/sim/simulation.h"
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

// The estimator a default scenario runs, one reading at a time (for "tracking" that is its
// snapshot, the model-inverting estimator; BM_TrackingUpdate below times the whole cycle).
const std::string& DefaultEstimatorName() {
  static const std::string name = sim::Scenario().estimator_name;
  return name;
}

// Every estimator by name, over the field of view and its bands.
void BM_Estimator(benchmark::State& state, const std::string& name) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const auto estimator = estimation::MakeEstimator(name, sensor);
  const auto dirs =
      Directions(static_cast<double>(state.range(0)), static_cast<double>(state.range(1)));
  std::vector<sensor::Currents> currents;
  for (const auto& s : dirs) currents.push_back(sensor::MeasureCurrents(sensor, s));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(estimator->Estimate(currents[k++ & 4095]));
  state.SetLabel(name);
}
BENCHMARK_CAPTURE(BM_Estimator, default, DefaultEstimatorName())
    ->Args({0, 90})
    ->Args({0, 60})
    ->Args({60, 90});
BENCHMARK_CAPTURE(BM_Estimator, model, std::string("model"))
    ->Args({0, 90})
    ->Args({0, 60})
    ->Args({60, 90});
BENCHMARK_CAPTURE(BM_Estimator, wls, std::string("wls"))->Args({0, 90});

// One control cycle of the tracking estimator along a realistic reading sequence: the body
// turns at 1°/s about an axis 45° off the boresight, so the Sun circles it at 40° and sweeps
// α from 5° to 85° over every azimuth; 3600 cycles of 0.1 s are one turn, so the sequence
// repeats without a jump. Arg 0: ideal currents; 1: noise 0.002 I_max, a 12-bit ADC and a
// 3σ dark threshold (those of `heliotrope compare`), with a gyro that measures the true rate.
void BM_TrackingUpdate(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const estimation::TrackingEstimator tracker(sensor);
  constexpr int kCycles = 3600;
  constexpr double kPeriodS = 0.1;
  const Eigen::Vector3d axis_S = SunFromAngles(DegToRad(45.0), DegToRad(10.0));
  const Eigen::Vector3d w_S = DegToRad(1.0) * axis_S;  // [rad/s]
  // The Sun at 40° from the axis, in the plane of the axis and the boresight.
  const Eigen::Vector3d sun0_S =
      Eigen::AngleAxisd(DegToRad(40.0), axis_S.cross(Eigen::Vector3d::UnitX()).normalized()) *
      axis_S;
  sensor::SensorErrors errors;
  if (state.range(0) == 1) {
    errors.noise_sigma = 0.002;
    errors.adc_bits = 12;
    errors.dark_threshold = 0.006;
  }
  Rng rng(2019);
  std::vector<sensor::Currents> readings(kCycles);
  for (int k = 0; k < kCycles; ++k) {
    // The Sun is fixed in N: in S it turns at −ω_S.
    const Eigen::Vector3d sun_S = Eigen::AngleAxisd(-w_S.norm() * kPeriodS * k, axis_S) * sun0_S;
    const std::array<double, 4> z{rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
    readings[static_cast<std::size_t>(k)] =
        sensor::ApplySensorErrors(sensor, errors, sensor::MeasureCurrents(sensor, sun_S), z);
  }
  estimation::TrackingState track;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        tracker.Update({.currents = readings[k], .w_S = w_S, .dt_s = kPeriodS}, &track));
    if (++k == readings.size()) k = 0;
  }
  state.counters["resets"] = static_cast<double>(track.resets);
}
BENCHMARK(BM_TrackingUpdate)->Arg(0)->Arg(1);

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

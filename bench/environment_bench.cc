// The cost of the environment per control cycle: Environment::At (the Kepler orbit, the
// ephemeris table's interpolation and the eclipse by both bodies) along Luna-25's 100 km
// polar lunar orbit, the simulation's 0.1 s cycle; and its parts. Compare with the
// simulation's cost per cycle (bench_sim: a 3600 s run is 36,000 cycles).

#include <benchmark/benchmark.h>

#include <cmath>

#include "heliotrope/environment/eclipse.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/environment/orbit.h"

namespace heliotrope {
namespace {

environment::OrbitParams LunarOrbit() {
  environment::OrbitParams p;
  p.central_body = "moon";
  return p;  // the defaults: 100 km circular polar, 2023-08-21T12:00:00Z
}

void BM_EnvironmentAt(benchmark::State& state) {
  const auto world = environment::MakeEnvironment(LunarOrbit(), 3600.0);
  double t = 0.0, sum = 0.0;
  for (auto _ : state) {
    sum += world->At(t).fraction;
    t = t < 3600.0 ? t + 0.1 : 0.0;
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_EnvironmentAt);

void BM_KeplerAt(benchmark::State& state) {
  environment::OrbitParams p = LunarOrbit();
  p.eccentricity = 0.3;
  const environment::KeplerOrbit orbit(p, environment::kMoonMuKm3S2);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(orbit.At(t));
    t += 0.1;
  }
}
BENCHMARK(BM_KeplerAt);

void BM_Occult(benchmark::State& state) {
  const Eigen::Vector3d sun(environment::kAuKm, 0.0, 0.0);
  const Eigen::Vector3d earth(-100000.0, 380000.0, 0.0);
  double angle = 0.0;
  for (auto _ : state) {
    const Eigen::Vector3d moon = 1837.4 * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    benchmark::DoNotOptimize(environment::Occult(sun, moon, earth));
    angle += 1e-3;
  }
}
BENCHMARK(BM_Occult);

}  // namespace
}  // namespace heliotrope

BENCHMARK_MAIN();

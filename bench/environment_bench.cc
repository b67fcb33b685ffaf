// The cost of the environment per control cycle: Environment::At (the Kepler orbit, the
// ephemeris table's interpolation and the eclipse by both bodies) along Luna-25's 100 km
// polar lunar orbit, the simulation's 0.1 s cycle; and its parts. Compare with the
// simulation's cost per cycle (bench_sim: a 3600 s run is 36,000 cycles). And the Moon's
// reflected light on the cells (heliotrope/environment/albedo.h), not yet in the simulation.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "heliotrope/environment/albedo.h"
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

// The four cells' reflected light from the Moon at the argument's altitude [km], over 4,096
// geometries with the nadir and the Sun uniform on the sphere (fixed seed): the median cost
// of one call, the geometries where nothing lit is in view (about 40 %) included.
void BM_ReflectedCurrents(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  std::vector<environment::AlbedoView> views;
  std::uint64_t x = 88172645463325252ull;  // xorshift64: a fixed, portable sequence
  auto uniform = [&x] {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    return (x >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  auto direction = [&] {
    for (;;) {
      const Eigen::Vector3d v(uniform(), uniform(), uniform());
      if (v.squaredNorm() > 1e-3 && v.squaredNorm() <= 1.0) return v;
    }
  };
  const double altitude_km = static_cast<double>(state.range(0));
  for (int i = 0; i < 4096; ++i) {
    views.push_back(environment::MakeAlbedoView(direction(), direction(), environment::kMoonRadiusKm,
                                                 environment::kMoonRadiusKm + altitude_km));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(environment::ReflectedCurrents(sensor, views[i], 0.12));
    i = (i + 1) % views.size();
  }
}
BENCHMARK(BM_ReflectedCurrents)->Arg(100)->Arg(1000)->Arg(10000);

}  // namespace
}  // namespace heliotrope

BENCHMARK_MAIN();

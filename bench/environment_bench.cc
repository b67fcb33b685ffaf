// The cost of the environment per control cycle: Environment::At (the Kepler orbit, the
// ephemeris table's interpolation and the eclipse by both bodies) along Luna-25's 100 km
// polar lunar orbit, the simulation's 0.1 s cycle; and its parts. Compare with the
// simulation's cost per cycle (bench_sim: a 3600 s run is 36,000 cycles). And the Moon's
// reflected light on the cells (heliotrope/environment/albedo.h), not yet in the simulation.

#include <benchmark/benchmark.h>

#include <algorithm>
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

// 4,096 geometries with the nadir and the Sun uniform on the sphere (fixed seed), the Moon at
// `altitude_km`; with `fully_lit`, each Sun turned into the cone that lights the whole visible
// disc (its angle from the zenith scaled into [0, 90° − γ_m)).
std::vector<environment::AlbedoView> AlbedoViews(double altitude_km, bool fully_lit) {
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
  for (int i = 0; i < 4096; ++i) {
    environment::AlbedoView view = environment::MakeAlbedoView(
        direction(), direction(), environment::kMoonRadiusKm,
        environment::kMoonRadiusKm + altitude_km);
    if (fully_lit) {
      const Eigen::Vector3d zenith = -view.body_S;
      const double psi = std::acos(std::clamp(view.sun_S.dot(zenith), -1.0, 1.0));
      const double limit = std::asin(view.sin_angular_radius) * 0.999;  // 90° − γ_m
      const Eigen::Vector3d across = (view.sun_S - zenith * zenith.dot(view.sun_S)).normalized();
      const double scaled = psi / 3.141592653589793 * limit;
      view.sun_S = std::cos(scaled) * zenith + std::sin(scaled) * across;
    }
    views.push_back(view);
  }
  return views;
}

// The four cells' reflected light from the Moon at the argument's altitude [km]: the median
// cost of one integration, the geometries where nothing lit is in view (about 40 %) included.
void BM_ReflectedCurrents(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const std::vector<environment::AlbedoView> views =
      AlbedoViews(static_cast<double>(state.range(0)), false);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(environment::ReflectedCurrents(sensor, views[i], 0.12));
    i = (i + 1) % views.size();
  }
}
BENCHMARK(BM_ReflectedCurrents)->Arg(100)->Arg(1000)->Arg(10000);

// The same for fully lit views at 100 km, integrated and looked up in the table (its nodes
// integrated before the timing starts).
void BM_FullyLitIntegrated(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const std::vector<environment::AlbedoView> views = AlbedoViews(100.0, true);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(environment::ReflectedCurrents(sensor, views[i], 0.12));
    i = (i + 1) % views.size();
  }
}
BENCHMARK(BM_FullyLitIntegrated);

void BM_FullyLitTable(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const std::vector<environment::AlbedoView> views = AlbedoViews(100.0, true);
  const environment::ReflectedLightTable table(sensor, views.front().sin_angular_radius);
  for (const environment::AlbedoView& view : views) table.FullyLitCurrents(view, 0.12);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(table.FullyLitCurrents(views[i], 0.12));
    i = (i + 1) % views.size();
  }
}
BENCHMARK(BM_FullyLitTable);

// The same 4,096 bodies at 100 km with the Sun within 1° of the boresight (the constant solar
// orientation), most with the terminator in view: the integration, and the lookup in the
// table's second grid (its nodes integrated before the timing starts).
std::vector<environment::AlbedoView> BoresightSunViews() {
  std::vector<environment::AlbedoView> views = AlbedoViews(100.0, false);
  for (std::size_t i = 0; i < views.size(); ++i) {
    const double offset_rad = 0.017 * static_cast<double>(i % 7) / 7.0, around = 0.9 * static_cast<double>(i);
    views[i].sun_S = Eigen::Vector3d(std::cos(offset_rad), std::sin(offset_rad) * std::cos(around),
                                     std::sin(offset_rad) * std::sin(around));
  }
  return views;
}

void BM_BoresightSunIntegrated(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const std::vector<environment::AlbedoView> views = BoresightSunViews();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(environment::ReflectedCurrents(sensor, views[i], 0.12));
    i = (i + 1) % views.size();
  }
}
BENCHMARK(BM_BoresightSunIntegrated);

void BM_BoresightSunTable(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const std::vector<environment::AlbedoView> views = BoresightSunViews();
  const environment::ReflectedLightTable table(sensor, views.front().sin_angular_radius);
  for (const environment::AlbedoView& view : views) table.BoresightSunCurrents(view, 0.12);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(table.BoresightSunCurrents(views[i], 0.12));
    i = (i + 1) % views.size();
  }
}
BENCHMARK(BM_BoresightSunTable);

// The Earth seen from the Moon (k = 0.0166, ρ = 0.3): a point, Lambert's phase law.
void BM_PointBody(benchmark::State& state) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  std::vector<environment::AlbedoView> views = AlbedoViews(100.0, false);
  for (environment::AlbedoView& view : views) view.sin_angular_radius = 6378.1 / 384400.0;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(environment::ReflectedCurrents(sensor, views[i], 0.3));
    i = (i + 1) % views.size();
  }
}
BENCHMARK(BM_PointBody);

}  // namespace
}  // namespace heliotrope

BENCHMARK_MAIN();

// The per-cycle path must not allocate. This test binary replaces malloc, calloc, realloc and
// the global operator new with counting versions (glibc's own allocator underneath); a test
// arms the counter around exactly what must not allocate — for the simulation, the whole
// loop of a real run, between its set-up and its result.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "heliotrope/control/controller.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/environment/ephemeris.h"
#include "heliotrope/environment/time_scales.h"
#include "heliotrope/estimation/consistency.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/fault/fault.h"
#include "heliotrope/hil/split.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sim/run.h"

// The replaced operators pair malloc with free by design; GCC cannot see that through inlining.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

void CountAllocation() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}

void Arm() {
  g_allocations = 0;
  g_armed = true;
}
long Disarm() {
  g_armed = false;
  return g_allocations.load();
}
}  // namespace

// The C allocator, through glibc's own entry points. (Under AddressSanitizer, which owns
// malloc, only operator new is counted.)
#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  CountAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  CountAllocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  CountAllocation();
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}
#define HELIOTROPE_COUNTS_MALLOC 1
#endif

void* operator new(std::size_t size) {
  CountAllocation();
#ifdef HELIOTROPE_COUNTS_MALLOC
  void* p = __libc_malloc(size == 0 ? 1 : size);  // not counted a second time
#else
  void* p = std::malloc(size == 0 ? 1 : size);
#endif
  if (p != nullptr) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace heliotrope {
namespace {

// The test turn of docs/control.md with every effect that draws noise or runs a branch of
// its own: sensor errors, a misaligned sensor, a noisy, biased gyro.
sim::Scenario NoisyTurn(const std::string& estimator) {
  sim::Scenario s;
  s.estimator_name = estimator;
  s.q_NB = sim::AttitudeFromSunAngles(DegToRad(85.0), DegToRad(30.0), s.sensor_mount.R_BS, s.sun_N);
  s.w_NB_B = Eigen::Vector3d(DegToRad(0.05), DegToRad(-0.03), DegToRad(0.02));
  s.sensor_errors.noise_sigma = 1e-3;
  s.sensor_misalignment_rad = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  s.gyro.arw_rad_sqrt_s = 1e-5;
  s.gyro.bias_rad_s = Eigen::Vector3d(1e-6, 0.0, -2e-6);
  s.consistency_tolerance = estimation::kDefaultConsistencyTolerance;
  s.time_limit_s = 900.0;
  return s;
}

class SimulationAllocationTest : public ::testing::TestWithParam<std::string_view> {};

// Every kind of injected fault, each for a while (docs/faults.md).
std::vector<fault::Fault> EveryFault() {
  using fault::Component;
  using fault::Kind;
  return {{Component::kCell, 3, Kind::kNoisy, 100.0, 20.0, 0.02},
          {Component::kCell, 2, Kind::kScale, 120.0, 20.0, 0.7},
          {Component::kCell, 1, Kind::kStuck, 140.0, 20.0, 0.3},
          {Component::kCell, 4, Kind::kDead, 160.0, 20.0},
          {Component::kCell, 1, Kind::kStuckMax, 180.0, 20.0},
          {Component::kThruster, 5, Kind::kStuckOn, 100.0, 2.0},
          {Component::kThruster, 2, Kind::kStuckOff, 0.0},
          {Component::kThruster, 3, Kind::kScale, 0.0, 900.0, 0.5},
          {Component::kGyro, 2, Kind::kStuck, 500.0, 20.0},
          {Component::kGyro, 0, Kind::kBiasStep, 520.0, 20.0, 1e-3},
          {Component::kGyro, 1, Kind::kNoisy, 540.0, 20.0, 1e-3}};
}

TEST_P(SimulationAllocationTest, NoCycleOfARealRunAllocates) {
  for (const std::string_view variant : {"ideal", "noisy", "faulty"}) {
    sim::Scenario s = NoisyTurn(std::string(GetParam()));
    if (variant == "ideal") {
      s.sensor_errors = {};
      s.sensor_misalignment_rad.setZero();
      s.gyro = {};
    }
    if (variant == "faulty") s.faults = EveryFault();
    s.stop_at_success = false;
    sim::SimulationRun run(sim::BuildSpacecraftModel(s));  // set-up: allocates
    long cycles = 0;
    Arm();
    while (run.Step()) ++cycles;
    const long allocations = Disarm();
    const sim::RunResult r = run.Result();
    EXPECT_EQ(allocations, 0) << GetParam() << ", " << variant << ": " << r.failure;
    EXPECT_GT(cycles, 1000);
    EXPECT_GT(r.pulses, 0);
    EXPECT_GT(r.modes.size(), 1U);
  }
}

// Split as on a bench (heliotrope/hil/split.h): the plant's stages, the packets both ways
// and the flight software's stages, with faults for the fault management to act on.
TEST(AllocationTest, NoCycleOfASplitRunAllocates) {
  sim::Scenario s = NoisyTurn("tracking");
  s.faults = EveryFault();
  s.stop_at_success = false;
  const auto model = sim::BuildSpacecraftModel(s);
  hil::InProcessLink link(model);
  const hil::FlightLinkStage stage(&link);
  sim::SimulationRun run(model, {}, hil::PlantStages(stage));
  long cycles = 0;
  Arm();
  while (run.Step()) ++cycles;
  const long allocations = Disarm();
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(cycles, 1000);
  EXPECT_GT(run.Result().pulses, 0);
}

INSTANTIATE_TEST_SUITE_P(EveryEstimator, SimulationAllocationTest,
                         ::testing::ValuesIn(estimation::EstimatorNames().begin(),
                                             estimation::EstimatorNames().end()),
                         [](const auto& test) { return std::string(test.param); });

TEST(AllocationTest, SensorModelAndEstimatorsDoNotAllocate) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::string_view name : estimation::EstimatorNames()) {
    const auto estimator = estimation::MakeEstimator(name, sensor);
    estimation::EstimatorState state;
    double sink = 0.0;
    Arm();
    for (int k = 0; k < 2000; ++k) {
      sensor::Currents i =
          sensor::MeasureCurrents(sensor, SunFromAngles(DegToRad(0.045 * k), DegToRad(3.0 * k)));
      // A few readings off the model: a face lit by noise (the search), opposite faces lit
      // (inconsistent), bad currents.
      if (k % 50 == 1 && i[1] == 0.0) i[1] = 0.012;
      if (k % 50 == 3) i = {0.1, 0.1, 0.0, 0.0};
      if (k % 50 == 5) i = {nan, 0.0, 0.0, 0.0};
      if (k % 50 == 7) i = {-1.0, 0.0, 0.0, 0.0};
      if (k % 50 == 9) i = {2.0, 0.0, 0.0, 0.0};
      const estimation::SunEstimate e =
          estimator->Update({i, Eigen::Vector3d(0.001, 0.0, -0.002), 0.1}, &state);
      sink += e.sun_S.x() + estimator->Estimate(i).sun_S.x();
      if (e.ok()) sink += estimation::GuardEstimate(sensor, i, e, 1e-3).sun_S.x();
    }
    EXPECT_EQ(Disarm(), 0) << name;
    EXPECT_GT(sink, 0.0);
  }
}

// scenarios/lunar_orbit.toml's orbit: 100 km, circular, polar, August 2023, a day of its epoch
// window in.
environment::OrbitParams LunarOrbit() {
  environment::OrbitParams p;
  p.central_body = "moon";
  p.epoch_utc = "2023-08-17T12:00:00Z";
  p.epoch_offset_s = 86400.0;
  p.semi_major_axis_km = 1837.4;
  p.eccentricity = 0.0;
  p.inclination_rad = DegToRad(71.215);
  p.raan_rad = DegToRad(141.610);
  return p;
}

// What the simulation asks every control cycle of a run with an orbit: the ephemeris table
// and the environment built on it (orbit, Sun, eclipse), over the run and a little beyond
// (the last interval extrapolates).
TEST(AllocationTest, EphemerisAndEnvironmentDoNotAllocate) {
  constexpr double kDurationS = 7200.0;  // scenarios/lunar_orbit.toml's time limit
  const environment::OrbitParams p = LunarOrbit();
  const environment::EphemerisTable table(
      environment::AddSeconds(environment::ParseUtc(p.epoch_utc), p.epoch_offset_s), kDurationS);
  const auto env = environment::MakeEnvironment(p, kDurationS);
  ASSERT_NE(env, nullptr);
  double sink = 0.0;
  double dark_s = 0.0;
  Arm();
  for (int k = 0; k <= 7300; ++k) {
    const double t_s = 1.0 * k;
    sink += table.At(t_s).sun_km.x() + table.At(t_s).moon_km_s.y();
    const environment::SunSample sample = env->At(t_s);
    sink += sample.sun_N.x() + environment::IrradianceScale(sample);
    if (sample.fraction < 1.0) dark_s += 1.0;
  }
  EXPECT_EQ(Disarm(), 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GT(dark_s, 0.0);  // the orbit's eclipse is on the path, its branch measured too
}

TEST(AllocationTest, TheCounterCounts) {
  Arm();
  auto* p = new double(1.0);
  EXPECT_EQ(Disarm(), 1);
  delete p;
#ifdef HELIOTROPE_COUNTS_MALLOC
  // Through a volatile pointer, so that the compiler cannot elide the calls.
  void* (*volatile allocate)(std::size_t) = &std::malloc;
  void* (*volatile reallocate)(void*, std::size_t) = &std::realloc;
  void* (*volatile allocate_zeroed)(std::size_t, std::size_t) = &std::calloc;
  Arm();
  void* a = allocate(64);
  a = reallocate(a, 4096);
  void* b = allocate_zeroed(8, 8);
  EXPECT_EQ(Disarm(), 3);
  std::free(a);
  std::free(b);
#endif
}

}  // namespace
}  // namespace heliotrope

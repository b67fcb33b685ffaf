// The three-cell paths and the cell isolation must not allocate. This test binary replaces
// malloc, calloc, realloc and the global operator new with counting versions (glibc's own
// allocator underneath), as heliotrope/sim/test/allocation_test.cc does, and arms the counter
// around exactly what must not allocate.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <vector>

#include "heliotrope/estimation/cell_isolation.h"
#include "heliotrope/estimation/consistency.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"

// The replaced operators pair malloc with free by design; GCC cannot see that through inlining.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

void CountAllocation() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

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

namespace heliotrope::estimation {
namespace {

TEST(ThreeCellAllocationTest, ExcludedFacePathsAndTheIsolationDoNotAllocate) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  std::vector<std::unique_ptr<SunEstimator>> estimators;
  for (const std::string_view name : EstimatorNames())
    estimators.push_back(MakeEstimator(name, sensor));
  const CellIsolator isolator(sensor);
  // Readings of every kind: every band of α, a faulty cell (dead, stuck), nonsense.
  std::vector<sensor::Currents> readings;
  for (double alpha_deg = 0.0; alpha_deg < 90.0; alpha_deg += 15.0) {
    for (double phi_deg = 0.0; phi_deg < 360.0; phi_deg += 67.0) {
      sensor::Currents i =
          sensor::MeasureCurrentsAt(sensor, DegToRad(alpha_deg), DegToRad(phi_deg));
      readings.push_back(i);
      i[1] = 0.0;
      readings.push_back(i);
      i[2] = 0.8;
      readings.push_back(i);
    }
  }
  readings.push_back({std::numeric_limits<double>::quiet_NaN(), 0.2, 0.3, 0.1});
  readings.push_back({1.0, 1.0, 1.0, 1.0});
  readings.push_back({0.0, 0.0, 0.0, 0.0});
  std::vector<EstimatorState> states(estimators.size());
  double sink = 0.0;
  g_allocations = 0;
  g_armed = true;
  for (const sensor::Currents& i : readings) {
    for (int x = 0; x < 4; ++x) {
      for (std::size_t k = 0; k < estimators.size(); ++k) {
        const SunEstimate e = estimators[k]->Estimate(i, x);
        const SunEstimate u =
            estimators[k]->Update({i, Eigen::Vector3d(0.001, 0.002, 0.0), 0.1, x}, &states[k]);
        sink += e.sun_S.x() + u.sun_S.x() + e.residual;
        if (e.ok()) sink += GuardEstimate(sensor, i, e, kDefaultConsistencyTolerance, x).sun_S.x();
      }
      sink += ModelResidual(sensor, i, Eigen::Vector3d::UnitX(), x);
    }
    const CellIsolation r = isolator.Isolate(i);
    sink += r.residual_without[0] + r.face;
  }
  sink += IsolateCell(sensor, readings.front(), kDefaultConsistencyTolerance).residual;
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_FALSE(std::isnan(sink));
}

}  // namespace
}  // namespace heliotrope::estimation

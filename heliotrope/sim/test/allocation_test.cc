// The per-step path (sensor model, estimator, guidance, control law, propagation) must not
// allocate: a counting global operator new, armed only around the calls under test.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include "heliotrope/control/controller.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/estimation/tracking_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"

// The replaced operators pair malloc with free by design; GCC cannot see that through inlining.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace heliotrope {
namespace {

TEST(AllocationTest, SensorModelAndEstimatorDoNotAllocate) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const auto estimator = estimation::MakeEstimator("paper", sensor);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double sink = 0.0;
  g_allocations = 0;
  g_armed = true;
  for (int a = 0; a <= 180; a += 3) {
    for (int p = 0; p < 360; p += 7) {
      const sensor::Currents i =
          sensor::MeasureCurrentsAt(sensor, DegToRad(a * 0.5), DegToRad(static_cast<double>(p)));
      sink += estimator->Estimate(i).sun_S.x();
    }
  }
  for (const sensor::Currents& bad : {sensor::Currents{nan, 0, 0, 0}, sensor::Currents{-1, 0, 0, 0},
                                      sensor::Currents{2, 0, 0, 0}, sensor::Currents{0, 0, 0, 0}}) {
    sink += estimator->Estimate(bad).sun_S.x();
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(sink, 0.0);
}

TEST(AllocationTest, ControlCycleDoesNotAllocate) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const auto estimator = estimation::MakeEstimator("paper", sensor);
  const dynamics::RigidBody body(Eigen::Vector3d(700, 650, 550).asDiagonal());
  const dynamics::ThrusterSet thrusters(dynamics::CouplesLayout(5.0, 1.0, 0.02, 220.0));
  const control::CsoController controller(control::ControllerParams{}, body, thrusters);
  control::ControllerState state;
  dynamics::BodyState x;
  x.w_NB_B = Eigen::Vector3d(0.01, -0.02, 0.005);
  dynamics::ThrusterTally tally;
  std::array<dynamics::Pulse, dynamics::kMaxPulses> pulses{};
  g_allocations = 0;
  g_armed = true;
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d sun_S = SunFromAngles(DegToRad(0.17 * k), DegToRad(7.0 * k));
    const sensor::Currents i = sensor::MeasureCurrents(sensor, sun_S);
    const estimation::SunEstimate e = estimator->Estimate(i);
    const Eigen::Vector3d guide =
        e.ok() ? control::SelectGuidanceVector(sensor, i, e, 1e-3).sun_S : e.sun_S;
    const control::ControlOutput out =
        controller.Step({.sun_valid = e.ok(), .sun_S = guide, .w_B = x.w_NB_B}, &state);
    const int n = controller.Pulses(out, pulses);
    x = dynamics::PropagateCycle(body, thrusters, x,
                                 std::span(pulses.data(), static_cast<std::size_t>(n)), 0.1, 0.05,
                                 Eigen::Vector3d::Zero(), &tally);
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(tally.pulses, 0);
}

TEST(AllocationTest, ModelAndTrackingEstimatorsDoNotAllocate) {
  const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  const auto model = estimation::MakeEstimator("model", sensor);
  const auto wls = estimation::MakeEstimator("wls", sensor);
  const estimation::TrackingEstimator tracking(sensor, control::DefaultMounting());
  estimation::TrackingState state;
  double sink = 0.0;
  g_allocations = 0;
  g_armed = true;
  for (int k = 0; k < 2000; ++k) {
    sensor::Currents i =
        sensor::MeasureCurrents(sensor, SunFromAngles(DegToRad(0.045 * k), DegToRad(3.0 * k)));
    // A few readings off the model: a face lit by noise (the search) or opposite faces lit
    // (inconsistent).
    if (k % 50 == 1 && i[1] == 0.0) i[1] = 0.012;
    if (k % 50 == 3) i = {0.1, 0.1, 0.0, 0.0};
    sink += model->Estimate(i).sun_S.x() + wls->Estimate(i).sun_S.x();
    sink += tracking.Update(i, Eigen::Vector3d(0.001, 0.0, -0.002), 0.1, &state).sun_S.x();
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(sink, 0.0);
}

TEST(AllocationTest, TheCounterCounts) {
  g_allocations = 0;
  g_armed = true;
  auto* p = new double(1.0);
  g_armed = false;
  delete p;
  EXPECT_EQ(g_allocations.load(), 1);
}

}  // namespace
}  // namespace heliotrope

// The flight software's fault detection, isolation and recovery in the loop (docs/faults.md,
// "Detection and isolation on board"): it changes nothing while nothing is wrong (bit for
// bit, and no detection across dispersed cases); it never detects before a fault starts; each
// monitor finds the faults it is built for and the run recovers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <new>
#include <vector>

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/fault/fdir.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::sim {
namespace {

using fault::Component;
using fault::Fault;
using fault::FdirEvent;
using fault::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Flown {
  RunResult result;
  std::vector<TraceRow> trace;
};

Flown Fly(const Scenario& s) {
  Flown f;
  f.result = RunSimulation(s, [&f](const TraceRow& row) { f.trace.push_back(row); });
  return f;
}

Scenario WithFault(Scenario s, const Fault& f) {
  s.faults.push_back(f);
  return s;
}

// A run's FDIR memory starts known, whatever the memory held before: built over bytes that
// read as NaN, every ring is zero (the commands' rate changes, read back once the gyro is
// replaced, reach before its replacement; unset, they made a case's result depend on the
// cases run before it on the same thread).
TEST(FdirRunTest, TheFdirStateStartsZeroedOverDirtyMemory) {
  alignas(fault::FdirState) static unsigned char buffer[sizeof(fault::FdirState)];
  std::memset(buffer, 0xFF, sizeof(buffer));
  auto* state = new (buffer) fault::FdirState;
  for (const Eigen::Vector3d& dw : state->dw_cmd_S) ASSERT_EQ(dw, Eigen::Vector3d::Zero());
  for (const auto& b : state->balance) ASSERT_EQ(b.dh_pred, Eigen::Vector3d::Zero());
  EXPECT_EQ(state->sun_rate_S, Eigen::Vector3d::Zero());
  state->~FdirState();
}

// With nothing wrong the FDIR only watches: the run with it is the run without it, every
// figure and every trace row.
TEST(FdirRunTest, WithoutAFaultTheRunIsTheOneWithoutFdirBitForBit) {
  Scenario on;
  on.time_limit_s = 400.0;
  Scenario off = on;
  off.fdir.enabled = false;
  const Flown a = Fly(on), b = Fly(off);
  EXPECT_TRUE(a.result.fdir_events.empty());
  EXPECT_EQ(a.result.success, b.result.success);
  EXPECT_EQ(a.result.fuel_kg, b.result.fuel_kg);
  EXPECT_EQ(a.result.acquisition_time_s, b.result.acquisition_time_s);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].q_NB.coeffs(), b.trace[k].q_NB.coeffs()) << a.trace[k].t_s;
    ASSERT_EQ(a.trace[k].w_B, b.trace[k].w_B) << a.trace[k].t_s;
    ASSERT_EQ(a.trace[k].fdir_flags, 0) << a.trace[k].t_s;
  }
}

// Dispersed cases (sensor errors, gyro noise and bias, inertia, thrust and alignment errors):
// the FDIR raises nothing in any of them.
TEST(FdirRunTest, DispersedFaultFreeCasesRaiseNoDetection) {
  Scenario base;
  base.time_limit_s = 600.0;
  const campaign::DispersionParams dispersion;
  for (long k = 0; k < 24; ++k) {
    const RunResult r = RunSimulation(campaign::MakeCase(base, dispersion, 1, k));
    EXPECT_TRUE(r.fdir_events.empty())
        << "case " << k << ": " << fault::DetectionLabels(r.fdir_events);
  }
}

// The test turn with sensor noise, a misaligned sensor and a noisy, biased gyro, with every
// estimator: no detection. (A dark face reads its noise: counted as lit, its fixes fit a band
// of directions and once blamed the gyro for the estimate's wander.)
TEST(FdirRunTest, ANoisyTestTurnRaisesNoDetectionWithAnyEstimator) {
  for (const std::string_view name : estimation::EstimatorNames()) {
    SCOPED_TRACE(name);
    Scenario s;
    s.estimator_name = std::string(name);
    s.sensor_errors.noise_sigma = 1e-3;
    s.sensor_misalignment_rad = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
    s.gyro.arw_rad_sqrt_s = 1e-5;
    s.gyro.bias_rad_s = Eigen::Vector3d(1e-6, 0.0, -2e-6);
    s.consistency_tolerance = estimation::kDefaultConsistencyTolerance;  // for the noise
    s.stop_at_success = false;
    s.time_limit_s = 900.0;
    const RunResult r = RunSimulation(s);
    EXPECT_TRUE(r.fdir_events.empty()) << fault::DetectionLabels(r.fdir_events);
    EXPECT_TRUE(r.success);
  }
}

// The lunar orbit of scenarios/lunar_orbit.toml and its campaign's dispersion.
struct LunarOrbit {
  Scenario base;
  campaign::DispersionParams dispersion;
  LunarOrbit() {
    base.orbit.central_body = "moon";
    base.orbit.epoch_utc = "2023-08-17T12:00:00Z";
    base.orbit.semi_major_axis_km = 1837.4;
    base.orbit.eccentricity = 0.0;
    base.orbit.inclination_rad = DegToRad(71.215);
    base.orbit.raan_rad = DegToRad(141.610);
    base.time_limit_s = 7200.0;
    dispersion.epoch_window_s = 35.0 * 86400.0;
  }
};

void ExpectNoDetectionThroughEclipses(const std::vector<long>& cases) {
  const LunarOrbit lunar;
  for (long k : cases) {
    SCOPED_TRACE(k);
    const RunResult r = RunSimulation(campaign::MakeCase(lunar.base, lunar.dispersion, 1, k));
    EXPECT_GT(r.eclipse_s, 0.0);
    EXPECT_TRUE(r.fdir_events.empty()) << fault::DetectionLabels(r.fdir_events);
    EXPECT_TRUE(r.success);
  }
}

// Three of the lunar campaign's cases (seed 1) that leave an eclipse near the boresight: the
// penumbra dims every cell alike, readings no full Sun explains, which a dimmed one does. No
// cell is blamed (each once was).
TEST(FdirRunTest, APenumbraIsNotTakenForAFaultyCell) { ExpectNoDetectionThroughEclipses({0, 2, 53}); }

// Three more (seed 1): leaving an eclipse with three faces lit, the dim readings fit a grazing
// Sun at full light, tens of degrees from the direction the faces give alone; taken as a good
// fix, that wrong direction made the track blame a cell once the light was full (case 538
// then failed). A fix must lie near its faces' scale-free direction (fdir.fix_scale_free_deg).
TEST(FdirRunTest, ADimmedSunFittedAtFullLightIsNoGoodFix) {
  ExpectNoDetectionThroughEclipses({538, 1145, 1730});
}

// Nothing is detected before the fault starts, and what is detected is on the faulty component.
void ExpectDetectedAfterStart(const RunResult& r, const Fault& f) {
  ASSERT_FALSE(r.fdir_events.empty()) << "not detected";
  for (const FdirEvent& e : r.fdir_events) {
    EXPECT_GE(e.detected_s, f.start_s);
    EXPECT_EQ(e.component, f.component) << fault::DetectionLabels(r.fdir_events);
  }
}

// A stuck-on thruster: an unexplained torque equal to its own; the valve test closes the
// candidates in turn and keeps the culprit closed; the spacecraft then reaches the Sun.
TEST(FdirRunTest, AStuckOnThrusterIsFoundByItsValveAndClosed) {
  for (int index : {1, 6, 11}) {
    SCOPED_TRACE(index);
    const Fault f{Component::kThruster, index, Kind::kStuckOn, 30.0};
    const Flown flown = Fly(WithFault(Scenario{}, f));
    ExpectDetectedAfterStart(flown.result, f);
    const auto d = fault::MatchDetections(std::vector{f}, flown.result.fdir_events).front();
    EXPECT_TRUE(d.detected);
    EXPECT_LT(d.detected_s - f.start_s, 10.0);
    EXPECT_TRUE(d.isolated);
    EXPECT_TRUE(flown.result.success);
    EXPECT_NE(flown.trace.back().fdir_closed & (1U << (index - 1)), 0U);
  }
}

// Without closable valves it is detected but fires on: the couple's two thrusters give the
// same torque, so which one is not told; the controller flies against it.
TEST(FdirRunTest, WithoutClosableValvesAStuckOnThrusterIsDetectedNotIsolated) {
  Scenario s;
  s.fdir.valves_closable = false;
  const Fault f{Component::kThruster, 3, Kind::kStuckOn, 30.0};
  const Flown flown = Fly(WithFault(s, f));
  ExpectDetectedAfterStart(flown.result, f);
  const auto d = fault::MatchDetections(std::vector{f}, flown.result.fdir_events).front();
  EXPECT_FALSE(d.isolated);
  EXPECT_EQ(flown.trace.back().fdir_closed, 0U);
}

// A stuck-off thruster: its couple gives half the torque it is commanded to; the group's
// believed effectiveness drops and the turn goes on with longer pulses.
TEST(FdirRunTest, AStuckOffThrusterDegradesItsGroupAndTheTurnGoesOn) {
  Scenario s;
  s.w_NB_B = Eigen::Vector3d(DegToRad(1.0), DegToRad(-0.8), DegToRad(0.9));  // firing at once
  for (int index = 1; index <= 12; index += 2) {
    SCOPED_TRACE(index);
    const Fault f{Component::kThruster, index, Kind::kStuckOff, 0.0};
    const Flown flown = Fly(WithFault(s, f));
    EXPECT_TRUE(flown.result.success);
    for (const FdirEvent& e : flown.result.fdir_events) EXPECT_EQ(e.component, Component::kThruster);
  }
}

// Both thrusters of a couple at a tenth of their thrust (two faults, beyond the single
// failure the design is for): the balance lowers the group's believed effectiveness, but never
// below the half one failed thruster leaves; the feedback flies through the rest.
TEST(FdirRunTest, ADegradedGroupKeepsAtLeastWhatOneFailedThrusterLeaves) {
  Scenario s;
  s.stop_at_success = false;
  s.time_limit_s = 600.0;
  s.faults = {{Component::kThruster, 1, Kind::kScale, 0.0, kInf, 0.1},
              {Component::kThruster, 2, Kind::kScale, 0.0, kInf, 0.1}};
  SimulationRun run(BuildSpacecraftModel(s));
  double lowest = 1.0;
  while (run.Step()) {
    for (double gain : run.state().fdir.group_gain) lowest = std::min(lowest, gain);
  }
  EXPECT_LT(lowest, 1.0);  // degraded
  EXPECT_GE(lowest, 0.5);
  EXPECT_TRUE(run.Result().success);
}

// A gyro axis frozen during the turn, while the thrusters fire: the momentum balance sees
// torque the gyro does not, on an axis whose reading never changes. The gyro is blamed and
// replaced — not a thruster, whose group a stuck gyro's balance would degrade to nothing —
// and the Sun is held.
TEST(FdirRunTest, AFrozenGyroAxisIsBlamedOnTheGyroNotOnAThruster) {
  Scenario s;
  s.stop_at_success = false;
  s.time_limit_s = 600.0;
  for (int axis : {1, 2}) {
    SCOPED_TRACE(axis);
    const Fault f{Component::kGyro, axis, Kind::kStuck, 30.0};
    const Flown flown = Fly(WithFault(s, f));
    ExpectDetectedAfterStart(flown.result, f);
    const auto d = fault::MatchDetections(std::vector{f}, flown.result.fdir_events).front();
    EXPECT_TRUE(d.isolated);
    EXPECT_TRUE(flown.result.failure.empty()) << flown.result.failure;
    EXPECT_LT(flown.result.final_pointing_err_rad, DegToRad(2.0));
  }
}

// A gyro bias step in hold: the Sun fixes do not move as the gyro says; the bias across the
// Sun line is measured from the miss and subtracted, the gyro kept, and the spacecraft goes on
// holding the Sun on a few grams of fuel. Across the Sun line (X, Y) every rate is then
// within the success criterion's bound; a bias on all three axes leaves its part about the
// Sun line, which the fixes cannot see.
TEST(FdirRunTest, AGyroBiasStepIsMeasuredFromTheSunAndCorrected) {
  Scenario s;
  s.stop_at_success = false;
  s.time_limit_s = 600.0;
  for (int axis : {0, 1, 2}) {
    SCOPED_TRACE(axis);
    const Fault f{Component::kGyro, axis, Kind::kBiasStep, 200.0, kInf, DegToRad(0.8)};
    const Flown flown = Fly(WithFault(s, f));
    ExpectDetectedAfterStart(flown.result, f);
    const auto d = fault::MatchDetections(std::vector{f}, flown.result.fdir_events).front();
    EXPECT_LT(d.detected_s - f.start_s, 15.0);
    EXPECT_TRUE(d.isolated);
    EXPECT_NE(flown.trace.back().fdir_flags & fault::kGyroCorrected, 0);
    EXPECT_EQ(flown.trace.back().fdir_flags & fault::kGyroReplaced, 0);
    EXPECT_LT(flown.result.final_pointing_err_rad, DegToRad(2.0));
    EXPECT_LT(flown.result.fuel_kg, 0.1);
    if (axis != 0) {
      EXPECT_LT(flown.result.final_rate_rad_s, s.success.rate_rad_s);
    }
  }
  // About body Z, the Sun line in hold, the fixes see nothing: a bias there goes undetected
  // (the controller turns the body about the Sun line to cancel it), and the Sun stays held.
  const Fault z{Component::kGyro, 3, Kind::kBiasStep, 200.0, kInf, DegToRad(0.8)};
  const Flown flown = Fly(WithFault(s, z));
  EXPECT_TRUE(flown.result.fdir_events.empty());
  EXPECT_LT(flown.result.final_pointing_err_rad, DegToRad(2.0));
}

// A cell stuck at half scale: readings no direction explains; the cell is found and excluded,
// and the estimators go on with three.
TEST(FdirRunTest, AStuckCellIsIsolatedAndExcluded) {
  for (int cell : {1, 2, 3, 4}) {
    SCOPED_TRACE(cell);
    const Fault f{Component::kCell, cell, Kind::kStuck, 20.0, kInf, 0.5};
    const Flown flown = Fly(WithFault(Scenario{}, f));
    ExpectDetectedAfterStart(flown.result, f);
    const auto d = fault::MatchDetections(std::vector{f}, flown.result.fdir_events).front();
    EXPECT_TRUE(d.isolated);
    EXPECT_EQ(flown.trace.back().fdir_excluded_face, cell - 1);
  }
}

TEST(FdirRunTest, DetectionLabelsReadBackAsTheyWereWritten) {
  const std::vector<FdirEvent> events{{Component::kCell, 2, 35.3, true},
                                      {Component::kThruster, 0, 41.25, false},
                                      {Component::kGyro, 0, 90.0, true}};
  EXPECT_EQ(fault::DetectionLabels(events), "cell2@35.3;thruster?@41.25;gyro@90");
  const auto back = fault::ParseDetectionLabels(fault::DetectionLabels(events));
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ((*back)[k].component, events[k].component);
    EXPECT_EQ((*back)[k].index, events[k].index);
    EXPECT_EQ((*back)[k].detected_s, events[k].detected_s);
    EXPECT_EQ((*back)[k].isolated, events[k].isolated);
  }
  EXPECT_EQ(fault::DetectionLabels({}), "none");
  EXPECT_TRUE(fault::ParseDetectionLabels("none")->empty());
  for (const char* bad : {"", "cell2", "cell2@", "cell2@x", "cell2@1;", "gyro3@1", "rocket1@2",
                          "cell0@1", "cell2@-1", "thruster@5"}) {
    EXPECT_FALSE(fault::ParseDetectionLabels(bad).has_value()) << bad;
  }
}

}  // namespace
}  // namespace heliotrope::sim

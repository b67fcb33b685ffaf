// The loop in the dark, with scripted environments (a fixed Sun hidden from t1 to t2, a
// penumbra ramp): the environment changes nothing when it is full sunlight at 1 AU; success
// counts from the first visible Sun and lies in full sunlight; the safe mode's bounded search
// and wait through a forced 30-minute eclipse, and the tracking estimator's coast through it.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string_view>
#include <vector>

#include "heliotrope/environment/environment.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/cycle.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::sim {
namespace {

// A Sun fixed in N (or turning slowly about N's z axis) at `distance_au`, hidden from `t1_s`
// to `t2_s`; with `ramp_s` > 0 the visible fraction falls linearly to 0 over the `ramp_s`
// before t1 and rises over the `ramp_s` after t2 (a penumbra).
class ScriptedEnvironment final : public environment::Environment {
 public:
  ScriptedEnvironment(double t1_s, double t2_s, double ramp_s = 0.0, double distance_au = 1.0,
                      double sun_rate_rad_s = 0.0)
      : t1_s_(t1_s),
        t2_s_(t2_s),
        ramp_s_(ramp_s),
        distance_au_(distance_au),
        sun_rate_rad_s_(sun_rate_rad_s) {}

  environment::SunSample At(double t_s) const override {
    environment::SunSample s;
    s.sun_N = Eigen::AngleAxisd(sun_rate_rad_s_ * t_s, Eigen::Vector3d::UnitZ()) *
              Eigen::Vector3d::UnitX();
    s.distance_au = distance_au_;
    s.fraction = Fraction(t_s);
    s.occulting = s.fraction < 1.0 ? environment::Body::kMoon : environment::Body::kNone;
    return s;
  }

  double Fraction(double t_s) const {
    if (t_s >= t1_s_ && t_s < t2_s_) return 0.0;
    if (ramp_s_ > 0.0 && t_s >= t1_s_ - ramp_s_ && t_s < t1_s_) return (t1_s_ - t_s) / ramp_s_;
    if (ramp_s_ > 0.0 && t_s >= t2_s_ && t_s < t2_s_ + ramp_s_) return (t_s - t2_s_) / ramp_s_;
    return 1.0;
  }

 private:
  double t1_s_, t2_s_, ramp_s_, distance_au_, sun_rate_rad_s_;
};

// The default test turn of `heliotrope simulate` (Sun first seen at α = 85°, φ = 30°).
Scenario TestTurn(const char* estimator) {
  Scenario s;
  s.estimator_name = estimator;
  return s;
}

struct Flown {
  RunResult result;
  std::vector<TraceRow> rows;
};

Flown Fly(const Scenario& s, std::shared_ptr<const environment::Environment> environment) {
  Flown flown;
  SimulationRun run(BuildSpacecraftModel(s, std::move(environment)),
                    [&](const TraceRow& row) { flown.rows.push_back(row); });
  while (run.Step()) {
  }
  flown.result = run.Result();
  return flown;
}

void ExpectSameRun(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.acquisition_time_s, b.acquisition_time_s);
  EXPECT_EQ(a.fuel_kg, b.fuel_kg);
  EXPECT_EQ(a.pulses, b.pulses);
  EXPECT_EQ(a.max_angle_err_rad, b.max_angle_err_rad);
  EXPECT_EQ(a.final_pointing_err_rad, b.final_pointing_err_rad);
  EXPECT_EQ(a.final_rate_rad_s, b.final_rate_rad_s);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t k = 0; k < a.modes.size(); ++k) EXPECT_EQ(a.modes[k].mode, b.modes[k].mode);
}

// Full sunlight at 1 AU scales the currents by exactly 1: the run is the one without an
// environment, bit for bit, and its eclipse figures are none.
TEST(EclipseTest, AnEnvironmentInFullSunlightAtOneAuChangesNothing) {
  for (const char* estimator : {"paper", "tracking"}) {
    const Scenario s = TestTurn(estimator);
    const Flown without = Fly(s, nullptr);
    const Flown with = Fly(s, std::make_shared<ScriptedEnvironment>(1e9, 1e9));
    ExpectSameRun(without.result, with.result);
    EXPECT_EQ(with.result.eclipse_s, 0.0);
    EXPECT_FALSE(with.result.eclipse_at_start);
    EXPECT_EQ(with.result.sun_first_visible_s, 0.0);
    EXPECT_FALSE(with.result.max_reacquisition_after_eclipse_s.has_value());
    // Without an environment the monitor skips the light's bookkeeping: the same figures.
    EXPECT_EQ(without.result.sun_first_visible_s, 0.0);
    EXPECT_EQ(without.result.eclipse_s, 0.0);
    EXPECT_FALSE(without.result.eclipse_at_start);
    EXPECT_FALSE(without.result.reacquisition_incomplete);
    EXPECT_EQ(without.rows.back().sun_fraction, 1.0);
  }
}

// A Sun that turns slowly in N (0.001°/s about N's z axis) is the one the sense stage sees,
// and the final pointing is measured against where it is at the end.
TEST(EclipseTest, TheSenseStageSeesTheEnvironmentsMovingSun) {
  const Scenario s = TestTurn("tracking");
  const auto env = std::make_shared<ScriptedEnvironment>(1e9, 1e9, 0.0, 1.0, DegToRad(0.001));
  const Flown flown = Fly(s, env);
  ASSERT_TRUE(flown.result.success);
  for (const TraceRow& row : flown.rows) {
    const Eigen::Vector3d sun_B = row.q_NB.conjugate() * env->At(row.t_s).sun_N;
    ASSERT_LT((sun_B - row.sun_B).norm(), 1e-12) << "t = " << row.t_s;
  }
  const TraceRow& last = flown.rows.back();
  ASSERT_EQ(last.t_s, flown.result.sim_time_s);
  const Eigen::Vector3d end_B = last.q_NB.conjugate() * env->At(last.t_s).sun_N;
  EXPECT_NEAR(flown.result.final_pointing_err_rad,
              AngleBetween(end_B, s.control.e_target_B.normalized()), 1e-12);
  EXPECT_LT(flown.result.final_pointing_err_rad, s.success.angle_rad);
}

// Hidden for the first 100 s: the Sun is first visible at 100 s, acquisition counts from
// there, and the eclipse is 100 s (1000 cycles of 0.1 s), at the start.
TEST(EclipseTest, AcquisitionCountsFromTheFirstVisibleSun) {
  const Scenario s = TestTurn("tracking");
  const Flown flown = Fly(s, std::make_shared<ScriptedEnvironment>(0.0, 100.0));
  const RunResult& r = flown.result;
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_TRUE(r.eclipse_at_start);
  EXPECT_NEAR(r.eclipse_s, 100.0, 1e-9);
  ASSERT_TRUE(r.sun_first_visible_s.has_value());
  EXPECT_NEAR(*r.sun_first_visible_s, 100.0, 1e-9);
  // The window's start, from the trace: the first cycle of the last good stretch.
  const double window_start_s = *r.acquisition_time_s + *r.sun_first_visible_s;
  EXPECT_GE(window_start_s, 100.0);
  EXPECT_NEAR(r.sim_time_s - window_start_s, s.success.window_s, 1e-6);
}

// The fuel a relay needs to stop a body rate w_B (about each axis, the couples' torque):
// Σ J_i |w_i| / (L Isp g0), with L the couple's lever arm (each couple: two thrusters).
double FuelToStop(const Scenario& s, const Eigen::Vector3d& w_B) {
  const CouplesParams couples;
  const double per_n_m_s = 1.0 / (couples.lever_arm_m * couples.isp_s * 9.80665);
  return (s.inertia_kg_m2.diagonal().cwiseProduct(w_B.cwiseAbs())).sum() * per_n_m_s;
}

constexpr double kEclipseStartS = 60.0;  // while turning: α ≈ 27° at 60 s
constexpr double kEclipseS = 1800.0;     // 30 minutes
constexpr double kExitS = kEclipseStartS + kEclipseS;

// The fixed-Sun test turn's acquisition time, the bound on the re-acquisition after exit.
double FixedSunAcquisitionS(const char* estimator) {
  const RunResult r = RunSimulation(TestTurn(estimator));
  EXPECT_TRUE(r.success);
  return *r.acquisition_time_s;
}

// The forced 30-minute eclipse with the paper's estimator (which cannot coast): a search of
// one bounded revolution from the eclipse's start, then wait, spending fuel only to damp the
// search's rate, then nothing; after the exit the turn re-acquires within the fixed-Sun
// turn's acquisition time.
TEST(EclipseTest, ThroughAThirtyMinuteEclipseThePaperRunSearchesOnceThenWaitsAndReacquires) {
  Scenario s = TestTurn("paper");
  const Flown flown = Fly(s, std::make_shared<ScriptedEnvironment>(kEclipseStartS, kExitS));
  const RunResult& r = flown.result;
  const double T = s.control.period_s;
  const double bound_s = s.control.search_max_turns * kTwoPi / s.control.search_rate_rad_s;
  double search_start_s = -1.0, wait_start_s = -1.0, last_search_s = -1.0;
  double fuel_at_wait = 0.0, fuel_late_wait = -1.0, fuel_at_exit = 0.0;
  Eigen::Vector3d w_at_wait = Eigen::Vector3d::Zero();
  for (const TraceRow& row : flown.rows) {
    ASSERT_TRUE(row.q_NB.coeffs().allFinite() && row.w_B.allFinite());
    if (row.t_s >= kExitS) break;
    if (row.mode == control::Mode::kSearch) {
      if (search_start_s < 0.0) search_start_s = row.t_s;
      last_search_s = row.t_s;
    }
    if (row.mode == control::Mode::kWait && wait_start_s < 0.0) {
      wait_start_s = row.t_s;
      fuel_at_wait = row.fuel_kg;
      w_at_wait = row.w_B;
    }
    if (wait_start_s >= 0.0 && fuel_late_wait < 0.0 && row.t_s >= wait_start_s + 300.0)
      fuel_late_wait = row.fuel_kg;
    fuel_at_exit = row.fuel_kg;
  }
  // The search starts with the eclipse and stops after its bounded revolution.
  EXPECT_NEAR(search_start_s, kEclipseStartS, T + 1e-9);
  ASSERT_GT(wait_start_s, 0.0);
  EXPECT_NEAR(wait_start_s - search_start_s, bound_s, T + 1e-6);
  EXPECT_LT(last_search_s, wait_start_s);  // no search after the bound
  // In wait: the search's rate damped (no more than stopping it costs, with a margin for the
  // relay's minimum pulses), then nothing more until the exit.
  EXPECT_GT(fuel_at_exit - fuel_at_wait, 0.0);
  EXPECT_LT(fuel_at_exit - fuel_at_wait, 1.5 * FuelToStop(s, w_at_wait));
  EXPECT_EQ(fuel_at_exit, fuel_late_wait);
  // After the exit: re-acquired within the fixed-Sun turn's acquisition time.
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_NEAR(r.eclipse_s, kEclipseS, 1e-6);
  const double reacquisition_s = *r.acquisition_time_s - kExitS;
  EXPECT_GE(reacquisition_s, 0.0);
  EXPECT_LT(reacquisition_s, FixedSunAcquisitionS("paper"));
}

// The same eclipse with the tracking estimator: the track coasts on the gyro, the spacecraft
// goes on turning to where the Sun is and holds there; no search at all, and at the exit the
// success window starts at once.
TEST(EclipseTest, ThroughAThirtyMinuteEclipseTheTrackingRunCoastsWithoutASearch) {
  const Scenario s = TestTurn("tracking");
  const Flown flown = Fly(s, std::make_shared<ScriptedEnvironment>(kEclipseStartS, kExitS));
  const RunResult& r = flown.result;
  for (const TraceRow& row : flown.rows) {
    ASSERT_NE(row.mode, control::Mode::kSearch) << "t = " << row.t_s;
    ASSERT_NE(row.mode, control::Mode::kWait) << "t = " << row.t_s;
  }
  ASSERT_TRUE(r.success) << r.failure;
  const double reacquisition_s = *r.acquisition_time_s - kExitS;
  EXPECT_GE(reacquisition_s, 0.0);
  EXPECT_LT(reacquisition_s, FixedSunAcquisitionS("tracking"));
  EXPECT_LT(reacquisition_s, 1.0);  // the spacecraft already points at the Sun
}

// A run that goes on past success (sim.stop_at_success = false) through an eclipse after
// acquisition reports the re-acquisition after its exit: with the tracking estimator (which
// coasts, holding the Sun on target) within the fixed-Sun turn's acquisition time; with the
// paper's (which searches from the eclipse's start, so at the exit the spacecraft has turned
// away, the Sun perhaps out of view) within the bounded search and a turn.
TEST(EclipseTest, AfterSuccessTheReacquisitionAfterEachEclipseExitIsReported) {
  for (const char* estimator : {"tracking", "paper"}) {
    Scenario s = TestTurn(estimator);
    s.stop_at_success = false;
    s.time_limit_s = 2400.0;
    const Flown flown = Fly(s, std::make_shared<ScriptedEnvironment>(600.0, 900.0));
    const RunResult& r = flown.result;
    ASSERT_TRUE(r.success) << estimator << ": " << r.failure;
    EXPECT_LT(*r.acquisition_time_s, 600.0);
    EXPECT_NEAR(r.eclipse_s, 300.0, 1e-6);
    ASSERT_EQ(r.reacquisitions_after_eclipse_s.size(), 1u) << estimator;
    ASSERT_TRUE(r.max_reacquisition_after_eclipse_s.has_value());
    EXPECT_EQ(*r.max_reacquisition_after_eclipse_s, r.reacquisitions_after_eclipse_s[0]);
    EXPECT_GE(r.reacquisitions_after_eclipse_s[0], 0.0);
    const double bound_s = std::string_view(estimator) == "paper"
                               ? s.control.search_max_turns * kTwoPi / s.control.search_rate_rad_s
                               : 0.0;
    EXPECT_LT(r.reacquisitions_after_eclipse_s[0], bound_s + FixedSunAcquisitionS(estimator))
        << estimator;
    EXPECT_FALSE(r.reacquisition_incomplete);
  }
}

// A penumbra ramp (the fraction falling linearly to 0 over 120 s, then rising again): the
// estimate degrades, but nothing is NaN and no run fails by divergence.
TEST(EclipseTest, APenumbraRampDegradesTheEstimateWithoutNanOrDivergence) {
  for (const char* estimator : {"paper", "wls", "model", "tracking"}) {
    Scenario s = TestTurn(estimator);
    s.time_limit_s = 1200.0;
    const Flown flown = Fly(s, std::make_shared<ScriptedEnvironment>(160.0, 400.0, 120.0, 1.0));
    const RunResult& r = flown.result;
    EXPECT_TRUE(r.failure.empty()) << estimator << ": " << r.failure;
    for (const TraceRow& row : flown.rows) {
      ASSERT_TRUE(std::isfinite(row.alpha_est_rad) && std::isfinite(row.phi_est_rad) &&
                  row.q_NB.coeffs().allFinite() && row.w_B.allFinite() &&
                  std::isfinite(row.fuel_kg))
          << estimator << " t = " << row.t_s;
    }
    EXPECT_TRUE(std::isfinite(r.max_angle_err_rad) && std::isfinite(r.final_pointing_err_rad));
    EXPECT_NEAR(r.eclipse_s, 240.0 + 240.0, 0.2) << estimator;
  }
}

// Beyond 1 AU the onboard rescaling (orbit.onboard_sun_distance) must not turn a cell that
// reads full scale into a reading above I_max, which the estimators reject as a fault: a cell
// whose scale factor is 5% high, facing the Sun at 1.0167 AU (the Earth's aphelion), gives
// 1.05 / 1.0337 of I_max before the electronics clip it to I_max; rescaled by r² it reads
// I_max, as it would at 1 AU, and the estimate is ok. (Unsaturated, the rescaling gave
// 1.0337 I_max and no estimate: the turn fell back to the search just short of the Sun.)
TEST(EclipseTest, TheOnboardRescalingSaturatesAtFullScale) {
  Scenario s = TestTurn("tracking");
  s.sensor_errors.scale = {0.05, 0.05, 0.05, 0.05};
  ASSERT_TRUE(s.orbit.onboard_sun_distance);
  const double distance_au = 1.0167;
  const SpacecraftModel model(s, std::make_shared<ScriptedEnvironment>(1e9, 1e9, 0.0, distance_au));
  for (int face = 0; face < 4; ++face) {
    RunState state(model);
    const Eigen::Vector3d face_B = model.R_SB.transpose() * model.sensor.normals()[face];
    state.x.q_NB = Eigen::Quaterniond::FromTwoVectors(face_B, model.environment->At(0.0).sun_N);
    Cycle cycle;
    SenseStage().Run(model, &state, &cycle);
    ASSERT_EQ(cycle.reading.currents[face], model.sensor.params().i_max)
        << "clipped, face " << face;
    EstimateStage().Run(model, &state, &cycle);
    for (double current : cycle.reading.currents) EXPECT_LE(current, model.sensor.params().i_max);
    EXPECT_TRUE(cycle.estimate.ok())
        << "face " << face << ", status " << static_cast<int>(cycle.estimate.status);
    EXPECT_LT(AngleBetween(cycle.estimate.sun_S, model.sensor.normals()[face]), DegToRad(2.0));
  }
}

}  // namespace
}  // namespace heliotrope::sim

#include "heliotrope/sim/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::sim {
namespace {

// The default test turn of `heliotrope simulate`: Sun first seen at α = 85°, φ = 30°, flown
// with the paper's recovery (these tests are about it; the default estimator is "tracking").
Scenario TestTurn(double alpha_deg = 85.0, double phi_deg = 30.0) {
  Scenario s;
  s.estimator_name = "paper";
  s.q_NB =
      AttitudeFromSunAngles(DegToRad(alpha_deg), DegToRad(phi_deg), s.sensor_mount.R_BS, s.sun_N);
  s.w_NB_B = Eigen::Vector3d(DegToRad(0.05), DegToRad(-0.03), DegToRad(0.02));
  return s;
}

std::vector<TraceRow> Trace(const Scenario& s, RunResult* result) {
  std::vector<TraceRow> rows;
  *result = RunSimulation(s, [&](const TraceRow& r) { rows.push_back(r); });
  return rows;
}

TEST(SimulationTest, InitialAttitudeShowsTheSunWhereAsked) {
  const Scenario s = TestTurn();
  const Eigen::Vector3d sun_S = s.sensor_mount.R_BS.transpose() * (s.q_NB.conjugate() * s.sun_N);
  EXPECT_NEAR(RadToDeg(OffBoresightAngle(sun_S)), 85.0, 1e-12);
  EXPECT_NEAR(RadToDeg(Azimuth(sun_S)), 30.0, 1e-12);
}

TEST(SimulationTest, DefaultTestTurnSucceedsAsFiguresNineToElevenShow) {
  RunResult r;
  const auto rows = Trace(TestTurn(), &r);
  ASSERT_TRUE(r.success);
  ASSERT_TRUE(r.acquisition_time_s.has_value());
  EXPECT_LT(*r.acquisition_time_s, 600.0);
  EXPECT_GT(r.fuel_kg, 0.0);
  EXPECT_GT(r.pulses, 0);
  // Fig. 9: α falls to ~0.
  EXPECT_LT(RadToDeg(rows.back().alpha_true_rad), 0.5);
  // Fig. 11: the Sun in B ends at (0, 0, −1).
  EXPECT_LT(AngleBetween(rows.back().sun_B, Eigen::Vector3d(0, 0, -1)), DegToRad(0.5));
  // Large recovery errors only where docs/specification.md §3 predicts them: above α_gr; exact
  // below.
  const double alpha_gr = sensor::AlphaGr(sensor::DefaultBeta());
  double max_err_below = 0.0, max_err_above = 0.0;
  for (const TraceRow& row : rows) {
    if (!row.estimate_valid) continue;
    const double err = AngleBetween(SunFromAngles(row.alpha_est_rad, row.phi_est_rad),
                                    SunFromAngles(row.alpha_true_rad, row.phi_true_rad));
    (row.alpha_true_rad <= alpha_gr ? max_err_below : max_err_above) =
        std::max(row.alpha_true_rad <= alpha_gr ? max_err_below : max_err_above, err);
  }
  EXPECT_LT(max_err_below, DegToRad(1e-6));
  EXPECT_GT(max_err_above, DegToRad(10.0));  // tens of degrees, as in the paper
  EXPECT_GT(RadToDeg(r.max_alpha_err_rad), 10.0);
}

TEST(SimulationTest, InconsistentReadingsAreCountedAndNotSteeredBy) {
  // A cell that has lost half its gain: whenever it is lit, no direction gives the four
  // readings. The estimators that fit the model say so; the controller treats such a cycle
  // as one without a reading (search), and the run counts them.
  Scenario s = TestTurn(40.0, 100.0);
  s.sensor_errors.scale[0] = -0.5;
  s.time_limit_s = 20.0;
  for (const char* name : {"tracking", "model"}) {
    s.estimator_name = name;
    RunResult r;
    const auto rows = Trace(s, &r);
    long unsteered = 0;
    for (const TraceRow& row : rows) {
      if (row.estimate_valid || row.lit == 0) continue;
      ++unsteered;
      EXPECT_EQ(row.mode, control::Mode::kSearch) << name << " at " << row.t_s << " s";
    }
    EXPECT_GT(r.inconsistent_readings, 0) << name;
    EXPECT_EQ(r.inconsistent_readings, unsteered) << name;
  }
  // The paper's method answers regardless: no reading is inconsistent for it.
  s.estimator_name = "paper";
  EXPECT_EQ(RunSimulation(s).inconsistent_readings, 0);
  // An ideal sensor gives none, with every estimator.
  for (const char* name : {"tracking", "model", "paper", "wls"}) {
    Scenario ideal = TestTurn();
    ideal.estimator_name = name;
    EXPECT_EQ(RunSimulation(ideal).inconsistent_readings, 0) << name;
  }
}

TEST(SimulationTest, SunBehindTheSpacecraftIsFoundBySearch) {
  RunResult r;
  Trace(TestTurn(150.0, 30.0), &r);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.sun_in_view_at_start);
  ASSERT_FALSE(r.modes.empty());
  EXPECT_EQ(r.modes.front().mode, control::Mode::kSearch);
  EXPECT_EQ(r.modes.back().mode, control::Mode::kHold);
}

TEST(SimulationTest, WithoutTheGuardThePapersRecoveryTurnsAwayFromTheSun) {
  // Why estimation::GuardEstimate exists: with the default α_M = 70° the two-face root at the
  // test turn's start lies across the boresight, and steering by it pushes the Sun out of
  // view again and again.
  Scenario s = TestTurn();
  s.guard_estimate = false;
  s.time_limit_s = 600.0;
  EXPECT_FALSE(RunSimulation(s).success);
}

TEST(SimulationTest, SameScenarioSameTraceBitForBit) {
  Scenario s = TestTurn(70.0, 200.0);
  s.gyro.arw_rad_sqrt_s = 1e-5;
  s.gyro.bias_rad_s = Eigen::Vector3d(1e-6, 0, -1e-6);
  RunResult a, b;
  const auto ta = Trace(s, &a), tb = Trace(s, &b);
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t k = 0; k < ta.size(); ++k) {
    ASSERT_EQ(ta[k].q_NB.coeffs(), tb[k].q_NB.coeffs()) << k;
    ASSERT_EQ(ta[k].w_B, tb[k].w_B) << k;
    ASSERT_EQ(ta[k].fuel_kg, tb[k].fuel_kg) << k;
  }
  EXPECT_EQ(a.fuel_kg, b.fuel_kg);
  EXPECT_EQ(a.acquisition_time_s, b.acquisition_time_s);
}

TEST(SimulationTest, ControlOffIsATorqueFreeBody) {
  Scenario s = TestTurn();
  s.control_enabled = false;
  s.time_limit_s = 600.0;
  RunResult r;
  const auto rows = Trace(s, &r);
  EXPECT_EQ(r.fuel_kg, 0.0);
  EXPECT_EQ(r.pulses, 0);
  const dynamics::RigidBody body(s.inertia_kg_m2);
  const auto energy = [&](const TraceRow& row) { return body.KineticEnergy({row.q_NB, row.w_B}); };
  EXPECT_LT(std::abs(energy(rows.back()) - energy(rows.front())) / energy(rows.front()), 1e-12);
}

TEST(SimulationTest, ScenarioIsValidated) {
  Scenario s = TestTurn();
  s.step_s = 0.03;  // does not divide 0.1 s
  EXPECT_THROW(RunSimulation(s), ParameterError);
  s = TestTurn();
  s.thrusters = dynamics::CouplesLayout(5.0, 1.0, 0.2, 220.0);  // minimum on-time > period
  EXPECT_THROW(RunSimulation(s), ParameterError);
  s = TestTurn();
  s.control.period_s = 0.02;
  s.step_s = 0.02;
  s.thrusters = dynamics::CouplesLayout(5.0, 1.0, 0.02, 220.0);  // min on-time = period: allowed
  EXPECT_NO_THROW(RunSimulation(s));
}

}  // namespace
}  // namespace heliotrope::sim

namespace heliotrope::sim {
namespace {

TEST(SimulationTest, TrackingEstimatorHoldsTheTestTurnWithinTwoDegrees) {
  // The tracking estimator's claim: after the first 10 s in view the tracking estimate is within 2°
  // of the truth, where the paper's recovery errs by tens of degrees.
  Scenario s = TestTurn();
  s.estimator_name = "tracking";
  const RunResult tracking = RunSimulation(s);
  s.estimator_name = "paper";
  const RunResult paper = RunSimulation(s);
  EXPECT_TRUE(tracking.success);
  EXPECT_LE(RadToDeg(tracking.max_angle_err_after_10s_rad), 2.0);
  EXPECT_GT(RadToDeg(paper.max_angle_err_after_10s_rad), 10.0);
}

TEST(SimulationTest, TrackingResolvesTheMirrorAmbiguityWithTheGyro) {
  // Start in the two-fold band (α = 68°, φ = 45°): a snapshot cannot tell the mirror fits
  // apart; the track, propagated by the gyro through the turn, keeps the right one once the
  // Sun has been seen where the fit is unique.
  Scenario s = TestTurn(80.0, 45.0);
  s.estimator_name = "tracking";
  const RunResult r = RunSimulation(s);
  EXPECT_TRUE(r.success);
  EXPECT_LE(RadToDeg(r.max_angle_err_after_10s_rad), 2.0);
}

}  // namespace
}  // namespace heliotrope::sim

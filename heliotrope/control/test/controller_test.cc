#include "heliotrope/control/controller.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::control {
namespace {

struct Fixture {
  dynamics::RigidBody body{Eigen::Vector3d(700, 650, 550).asDiagonal()};
  dynamics::ThrusterSet thrusters{dynamics::CouplesLayout(5.0, 1.0, 0.02, 220.0)};
  ControllerParams params;
  sensor::SensorMount mount;
};

ControlInput SunAt(double alpha_deg, double phi_deg,
                   const Eigen::Vector3d& w_B = Eigen::Vector3d::Zero()) {
  return {.sun_valid = true,
          .sun_S = SunFromAngles(DegToRad(alpha_deg), DegToRad(phi_deg)),
          .w_B = w_B};
}

TEST(ControllerTest, ModesFollowTheSunAndTheRates) {
  Fixture f;
  const CsoController c(f.params, f.mount, f.body, f.thrusters);
  ControllerState s;
  EXPECT_EQ(c.Step({.sun_valid = false, .sun_S = {}, .w_B = Eigen::Vector3d::Zero()}, &s).mode,
            Mode::kSearch);
  EXPECT_EQ(c.Step(SunAt(40, 10), &s).mode, Mode::kTurn);
  EXPECT_EQ(c.Step(SunAt(0.5, 10), &s).mode, Mode::kHold);
  EXPECT_EQ(c.Step(SunAt(2.0, 10), &s).mode, Mode::kHold);  // hysteresis: hold until 3°
  EXPECT_EQ(c.Step(SunAt(4.0, 10), &s).mode, Mode::kTurn);
  const Eigen::Vector3d fast(DegToRad(1.5), 0, 0);
  EXPECT_EQ(c.Step(SunAt(4.0, 10, fast), &s).mode, Mode::kRateDamping);
  EXPECT_EQ(c.Step(SunAt(4.0, 10, fast * 0.7), &s).mode, Mode::kRateDamping);  // above exit
  EXPECT_EQ(c.Step(SunAt(4.0, 10, fast * 0.5), &s).mode, Mode::kTurn);
}

TEST(ControllerTest, RelayHasADeadBandHysteresisAndMinimumImpulse) {
  Fixture f;
  const CsoController c(f.params, f.mount, f.body, f.thrusters);
  ControllerState s;
  s.mode = Mode::kRateDamping;
  const double db = f.params.rate_deadband_rad_s;
  const auto rate_x = [&](double w) {
    return c.Step(
        {.sun_valid = true, .sun_S = Eigen::Vector3d::UnitX(), .w_B = Eigen::Vector3d(w, 0, 0)},
        &s);
  };
  s.mode = Mode::kHold;                    // on target: the rate command is zero
  EXPECT_EQ(rate_x(0.9 * db).sign[0], 0);  // inside the dead band
  ControlOutput out = rate_x(1.1 * db);    // outside: fire −X, at least the minimum on-time
  EXPECT_EQ(out.sign[0], -1);
  EXPECT_DOUBLE_EQ(out.on_time_s[0], 0.02);
  EXPECT_EQ(rate_x(0.5 * db).sign[0], -1);  // hysteresis keeps firing above deadband·(1 − h)
  EXPECT_EQ(rate_x(0.3 * db).sign[0], 0);   // and stops below it
  out = rate_x(DegToRad(50.0));             // saturated: the whole period
  EXPECT_DOUBLE_EQ(out.on_time_s[0], f.params.period_s);
  std::array<dynamics::Pulse, dynamics::kMaxPulses> pulses{};
  EXPECT_EQ(c.Pulses(out, pulses), 2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(pulses[static_cast<std::size_t>(k)].start_s, 0.0);
    EXPECT_LT(f.thrusters.torque(pulses[static_cast<std::size_t>(k)].thruster).x(), 0.0);
  }
}

TEST(ControllerTest, TurnRateIsLimited) {
  Fixture f;
  const CsoController c(f.params, f.mount, f.body, f.thrusters);
  ControllerState s;
  s.mode = Mode::kTurn;
  // At the rate limit along the commanded direction, a large error asks for no more rate.
  const Eigen::Vector3d sun_B = f.mount.R_BS * SunFromAngles(DegToRad(80.0), 0.0);
  const CsoError e = ComputeCsoError(sun_B, f.params.e_target_B);
  const Eigen::Vector3d w = -e.sigma.normalized() * f.params.rate_limit_rad_s;
  const ControlOutput out = c.Step(SunAt(80.0, 0.0, w), &s);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out.sign[static_cast<std::size_t>(i)], 0) << i;
}

TEST(ControllerTest, ParametersAreValidated) {
  Fixture f;
  f.params.search_axis_B = Eigen::Vector3d(0, 0, 1);  // along the boresight (body −Z)
  EXPECT_THROW(ValidateControllerParams(f.params, f.mount), ParameterError);
  f.params = ControllerParams{};
  f.params.hysteresis = 1.0;
  EXPECT_THROW(ValidateControllerParams(f.params, f.mount), ParameterError);
  f.params = ControllerParams{};
  f.mount.R_BS(0, 0) = 0.5;
  EXPECT_THROW(ValidateControllerParams(f.params, f.mount), ParameterError);
  f.mount = sensor::SensorMount{};
  f.params = ControllerParams{};
  f.params.hold_exit_rad = 0.5 * f.params.hold_enter_rad;
  EXPECT_THROW(ValidateControllerParams(f.params, f.mount), ParameterError);
}

TEST(ControllerTest, PulsesAreNeverDropped) {
  // A layout of 24 thrusters (the most a set holds): two couples layouts on top of each other,
  // so each signed axis fires four thrusters.
  std::vector<dynamics::Thruster> layout = dynamics::CouplesLayout(5.0, 1.0, 0.02, 220.0);
  const std::vector<dynamics::Thruster> again = dynamics::CouplesLayout(5.0, 2.0, 0.02, 220.0);
  layout.insert(layout.end(), again.begin(), again.end());
  Fixture f;
  const CsoController c(f.params, f.mount, f.body, dynamics::ThrusterSet(layout));
  EXPECT_EQ(c.pulse_capacity(), 24U);
  ControlOutput out{
      .mode = Mode::kRateDamping, .on_time_s = {0.05, 0.06, 0.07}, .sign = {+1, -1, +1}};
  std::array<dynamics::Pulse, dynamics::kMaxPulses> pulses{};
  ASSERT_EQ(c.Pulses(out, pulses), 12);
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int k = 0; k < 12; ++k) {
    const dynamics::Pulse& p = pulses[static_cast<std::size_t>(k)];
    torque += c.thrusters().torque(p.thruster);
  }
  // Every thruster of the three groups fires: a couple of 10 N·m and one of 20 N·m per axis.
  EXPECT_TRUE(torque.isApprox(Eigen::Vector3d(30.0, -30.0, 30.0), 1e-12)) << torque.transpose();
  // A buffer short of the capacity is refused before anything is written, never truncated.
  std::array<dynamics::Pulse, 11> small{};
  EXPECT_THROW(c.Pulses(out, small), std::length_error);
  out.sign = {+1, 0, 0};
  EXPECT_THROW(c.Pulses(out, small), std::length_error);  // even when these few would fit
}

TEST(ControllerTest, OwnsItsThrusters) {
  // Built from a temporary set, the controller still fires the right thrusters: it keeps its
  // own copy, not a pointer to the caller's.
  Fixture f;
  const CsoController c(f.params, f.mount, f.body,
                        dynamics::ThrusterSet(dynamics::CouplesLayout(5.0, 1.0, 0.02, 220.0)));
  const ControlOutput out{
      .mode = Mode::kRateDamping, .on_time_s = {0.1, 0.0, 0.0}, .sign = {-1, 0, 0}};
  std::array<dynamics::Pulse, dynamics::kMaxPulses> pulses{};
  ASSERT_EQ(c.Pulses(out, pulses), 2);
  for (int k = 0; k < 2; ++k)
    EXPECT_LT(c.thrusters().torque(pulses[static_cast<std::size_t>(k)].thruster).x(), 0.0);
}

TEST(ControllerTest, ThrusterLayoutsBeyondTheBufferAreRefused) {
  std::vector<dynamics::Thruster> layout;
  for (int k = 0; k < 3; ++k) {
    const std::vector<dynamics::Thruster> more = dynamics::CouplesLayout(5.0, 1.0, 0.02, 220.0);
    layout.insert(layout.end(), more.begin(), more.end());
  }
  try {
    const dynamics::ThrusterSet set(layout);
    FAIL() << "36 thrusters accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("24"), std::string::npos) << e.what();
  }
}

// The safe mode in the dark: a bounded search (search_max_turns revolutions of search angle,
// at the search rate), then wait with the rates damped (ω_c = 0: the relay fires only against
// a rate outside the dead band), the search again after search_retry_s, and a lit face ends
// either at once.
TEST(ControllerTest, TheDarkSearchIsBoundedThenWaitsAndRetriesAndALitFaceEndsIt) {
  Fixture f;
  f.params.search_max_turns = 1.0;
  f.params.search_retry_s = 300.0;
  const CsoController c(f.params, f.mount, f.body, f.thrusters);
  const double T = f.params.period_s;
  const long search_cycles = std::lround(kTwoPi / f.params.search_rate_rad_s / T);  // 7200
  const long retry_cycles = std::lround(f.params.search_retry_s / T);
  ControllerState s;
  const ControlInput dark{.sun_valid = false, .sun_S = {}, .w_B = Eigen::Vector3d::Zero()};
  // The search runs for one revolution of search angle, no longer.
  long searched = 0;
  while (c.Step(dark, &s).mode == Mode::kSearch) ASSERT_LT(++searched, 2 * search_cycles);
  EXPECT_NEAR(static_cast<double>(searched), static_cast<double>(search_cycles), 1.0);
  EXPECT_EQ(s.mode, Mode::kWait);
  EXPECT_EQ(ModeName(Mode::kWait), "wait");
  // In wait, at rest: nothing fires; a rate inside the dead band: nothing; outside: damped.
  long waited = 1;
  const double db = f.params.rate_deadband_rad_s;
  for (; waited < retry_cycles / 2; ++waited) {
    const ControlOutput out = c.Step(dark, &s);
    ASSERT_EQ(out.mode, Mode::kWait);
    ASSERT_EQ(out.sign, (std::array<int, 3>{0, 0, 0}));
  }
  ControlOutput out =
      c.Step({.sun_valid = false, .sun_S = {}, .w_B = Eigen::Vector3d(0.9 * db, 0, 0)}, &s);
  EXPECT_EQ(out.mode, Mode::kWait);
  EXPECT_EQ(out.sign[0], 0);
  out = c.Step({.sun_valid = false, .sun_S = {}, .w_B = Eigen::Vector3d(0, -3.0 * db, 0)}, &s);
  EXPECT_EQ(out.mode, Mode::kWait);
  EXPECT_EQ(out.sign[1], +1);  // against the rate
  s.firing = {0, 0, 0};
  waited += 2;
  // After the retry period, the search again, from its first axis, as long as before.
  while (c.Step(dark, &s).mode == Mode::kWait) ASSERT_LT(++waited, 2 * retry_cycles);
  EXPECT_NEAR(static_cast<double>(waited), static_cast<double>(retry_cycles), 1.0);
  EXPECT_EQ(s.mode, Mode::kSearch);
  const ControlOutput searching = c.Step(dark, &s);
  EXPECT_EQ(searching.mode, Mode::kSearch);
  EXPECT_EQ(searching.sign[0], +1);  // about +X (search_axis_b) at 0.5°/s, from rest
  searched = 2;
  while (c.Step(dark, &s).mode == Mode::kSearch) ASSERT_LT(++searched, 2 * search_cycles);
  EXPECT_NEAR(static_cast<double>(searched), static_cast<double>(search_cycles), 1.0);
  // A lit face ends the wait once it has lasted sun_confirm_s (2 s: 20 cycles).
  EXPECT_EQ(s.mode, Mode::kWait);
  const long confirm_cycles = std::lround(f.params.sun_confirm_s / T);
  for (long k = 1; k < confirm_cycles; ++k) ASSERT_EQ(c.Step(SunAt(40, 10), &s).mode, Mode::kWait);
  EXPECT_EQ(c.Step(SunAt(40, 10), &s).mode, Mode::kTurn);
  // ... and the next dark spell starts a whole bounded search again.
  EXPECT_EQ(c.Step(dark, &s).mode, Mode::kSearch);
  EXPECT_EQ(s.wait_s, 0.0);
  EXPECT_EQ(s.search_spent_s, T);
}

// Brief readings in the dark (a cell whose bias puts it near the dark threshold, lit by noise
// one cycle in ten) end the search each time, as any reading does, but do not unbind it: the
// search still ends in wait after the bound of search time, and they do not end the wait.
// A reading one cycle short of sun_confirm_s neither; one that lasts it does, and resets both.
TEST(ControllerTest, BriefReadingsInTheDarkNeitherUnbindTheSearchNorEndTheWait) {
  Fixture f;
  f.params.search_max_turns = 1.0;
  f.params.search_retry_s = 300.0;
  const CsoController c(f.params, f.mount, f.body, f.thrusters);
  const double T = f.params.period_s;
  const long search_cycles = std::lround(kTwoPi / f.params.search_rate_rad_s / T);  // 7200
  const long confirm_cycles = std::lround(f.params.sun_confirm_s / T);
  const ControlInput dark{.sun_valid = false, .sun_S = {}, .w_B = Eigen::Vector3d::Zero()};
  ControllerState s;
  long searched = 0;
  long k = 0;
  for (; s.mode != Mode::kWait; ++k) {
    ASSERT_LT(k, 4 * search_cycles);
    const Mode mode = c.Step(k % 10 == 9 ? SunAt(40, 10) : dark, &s).mode;
    if (mode == Mode::kSearch) ++searched;
    if (k % 10 == 9) {
      ASSERT_EQ(mode, Mode::kTurn) << "a reading ends a search at once";
    }
  }
  EXPECT_NEAR(static_cast<double>(searched), static_cast<double>(search_cycles), 1.0);
  // In wait: brief readings, and one a cycle short of the confirmation, leave it waiting.
  for (long n = 0; n < 100; ++n)
    ASSERT_EQ(c.Step(n % 10 == 8 ? SunAt(40, 10) : dark, &s).mode, Mode::kWait);
  for (long n = 1; n < confirm_cycles; ++n) ASSERT_EQ(c.Step(SunAt(40, 10), &s).mode, Mode::kWait);
  ASSERT_EQ(c.Step(dark, &s).mode, Mode::kWait);
  ASSERT_GT(s.wait_s, 100 * T);
  for (long n = 1; n < confirm_cycles; ++n) ASSERT_EQ(c.Step(SunAt(40, 10), &s).mode, Mode::kWait);
  EXPECT_EQ(c.Step(SunAt(40, 10), &s).mode, Mode::kTurn);
  EXPECT_EQ(s.wait_s, 0.0);
  EXPECT_EQ(s.search_spent_s, 0.0);
}

TEST(ControllerTest, TheSearchBoundAndRetryAreValidated) {
  Fixture f;
  f.params.search_max_turns = 0.0;
  EXPECT_THROW(CsoController(f.params, f.mount, f.body, f.thrusters), ParameterError);
  f.params.search_max_turns = 1.0;
  f.params.search_retry_s = -1.0;
  EXPECT_THROW(CsoController(f.params, f.mount, f.body, f.thrusters), ParameterError);
}

}  // namespace
}  // namespace heliotrope::control

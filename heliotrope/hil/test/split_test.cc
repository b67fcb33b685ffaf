// The simulation split in two (heliotrope/hil/split.h): the plant's cycle with the flight
// software behind a link gives exactly what the simulation gives in one process — every
// trace row and every figure of the result, bit for bit — whatever the run exercises:
// the test turn, a lunar orbit with its eclipse and reflected light, an ADC and noise,
// and faults that the fault management finds, isolates and closes valves for. Then what the
// plant does with a missing command.

#include "heliotrope/hil/split.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "heliotrope/fault/fault.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::hil {
namespace {

using fault::Component;
using fault::Fault;
using fault::Kind;

struct Flown {
  sim::RunResult result;
  std::vector<sim::TraceRow> trace;
  long cycles = 0;
};

Flown FlyAlone(const sim::Scenario& s) {
  Flown f;
  sim::SimulationRun run(sim::BuildSpacecraftModel(s),
                         [&f](const sim::TraceRow& row) { f.trace.push_back(row); });
  while (run.Step()) {
  }
  f.result = run.Result();
  return f;
}

Flown FlySplit(const sim::Scenario& s, FlightLink* link) {
  Flown f;
  const FlightLinkStage stage(link);
  sim::SimulationRun run(
      sim::BuildSpacecraftModel(s), [&f](const sim::TraceRow& row) { f.trace.push_back(row); },
      PlantStages(stage));
  while (run.Step()) ++f.cycles;
  f.result = run.Result();
  return f;
}

Flown FlySplit(const sim::Scenario& s) {
  InProcessLink link(sim::BuildSpacecraftModel(s));
  return FlySplit(s, &link);
}

template <typename T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

void ExpectSameRow(const sim::TraceRow& a, const sim::TraceRow& b) {
  EXPECT_TRUE(SameBits(a.t_s, b.t_s));
  EXPECT_TRUE(SameBits(a.alpha_true_rad, b.alpha_true_rad));
  EXPECT_EQ(a.estimate_valid, b.estimate_valid);
  EXPECT_TRUE(SameBits(a.alpha_est_rad, b.alpha_est_rad));
  EXPECT_TRUE(SameBits(a.phi_est_rad, b.phi_est_rad));
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(SameBits(a.sun_B[k], b.sun_B[k]));
    EXPECT_TRUE(SameBits(a.w_B[k], b.w_B[k]));
  }
  EXPECT_TRUE(SameBits(a.q_NB.coeffs()[3], b.q_NB.coeffs()[3]));
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.lit, b.lit);
  EXPECT_TRUE(SameBits(a.fuel_kg, b.fuel_kg));
  EXPECT_TRUE(SameBits(a.sun_fraction, b.sun_fraction));
  EXPECT_EQ(a.fdir_flags, b.fdir_flags);
  EXPECT_EQ(a.fdir_excluded_face, b.fdir_excluded_face);
  EXPECT_EQ(a.fdir_closed, b.fdir_closed);
  EXPECT_EQ(a.fdir_testing, b.fdir_testing);
  EXPECT_TRUE(SameBits(a.albedo, b.albedo));
  EXPECT_TRUE(SameBits(a.currents, b.currents));
  EXPECT_EQ(a.thrusters_on, b.thrusters_on);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(SameBits(a.moon_B[k], b.moon_B[k]));
    EXPECT_TRUE(SameBits(a.earth_B[k], b.earth_B[k]));
  }
  EXPECT_TRUE(SameBits(a.moon_radius_rad, b.moon_radius_rad));
  EXPECT_TRUE(SameBits(a.earth_radius_rad, b.earth_radius_rad));
}

void ExpectSameRun(const sim::Scenario& s) {
  const Flown alone = FlyAlone(s);
  const Flown split = FlySplit(s);
  ASSERT_EQ(alone.trace.size(), split.trace.size());
  for (std::size_t k = 0; k < alone.trace.size(); ++k) {
    SCOPED_TRACE(k);
    ExpectSameRow(alone.trace[k], split.trace[k]);
    if (::testing::Test::HasFailure()) return;
  }
  const sim::RunResult &a = alone.result, &b = split.result;
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.acquisition_time_s, b.acquisition_time_s);
  EXPECT_TRUE(SameBits(a.fuel_kg, b.fuel_kg));
  EXPECT_EQ(a.pulses, b.pulses);
  EXPECT_TRUE(SameBits(a.impulse_n_s, b.impulse_n_s));
  EXPECT_EQ(a.sun_in_view_at_start, b.sun_in_view_at_start);
  EXPECT_TRUE(SameBits(a.max_alpha_err_rad, b.max_alpha_err_rad));
  EXPECT_TRUE(SameBits(a.max_phi_err_rad, b.max_phi_err_rad));
  EXPECT_TRUE(SameBits(a.max_angle_err_rad, b.max_angle_err_rad));
  EXPECT_TRUE(SameBits(a.final_pointing_err_rad, b.final_pointing_err_rad));
  EXPECT_TRUE(SameBits(a.final_rate_rad_s, b.final_rate_rad_s));
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  EXPECT_EQ(a.inconsistent_readings, b.inconsistent_readings);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t k = 0; k < a.modes.size(); ++k) {
    EXPECT_EQ(a.modes[k].t_s, b.modes[k].t_s);
    EXPECT_EQ(a.modes[k].mode, b.modes[k].mode);
  }
  EXPECT_EQ(a.eclipse_s, b.eclipse_s);
  EXPECT_EQ(a.reacquisitions_after_eclipse_s, b.reacquisitions_after_eclipse_s);
  EXPECT_TRUE(SameBits(a.max_albedo_current, b.max_albedo_current));
  ASSERT_EQ(a.fdir_events.size(), b.fdir_events.size());
  for (std::size_t k = 0; k < a.fdir_events.size(); ++k) {
    EXPECT_EQ(a.fdir_events[k].component, b.fdir_events[k].component);
    EXPECT_EQ(a.fdir_events[k].index, b.fdir_events[k].index);
    EXPECT_EQ(a.fdir_events[k].detected_s, b.fdir_events[k].detected_s);
    EXPECT_EQ(a.fdir_events[k].isolated, b.fdir_events[k].isolated);
  }
  EXPECT_EQ(a.failure, b.failure);
}

TEST(SplitTest, TheTestTurnIsTheSimulationsBitForBit) {
  const Flown alone = FlyAlone(sim::Scenario{});
  ASSERT_TRUE(alone.result.success);
  ExpectSameRun(sim::Scenario{});
}

// Noise on the cells and the gyro (the plant's random draws), a 12-bit ADC, a misaligned
// sensor, with the model estimator.
TEST(SplitTest, NoiseAnAdcAndTheModelEstimatorAreTheSimulations) {
  sim::Scenario s;
  s.sensor_errors.noise_sigma = 2e-3;
  s.sensor_errors.adc_bits = 12;
  s.gyro.arw_rad_sqrt_s = 1e-5;
  s.gyro.bias_rad_s = Eigen::Vector3d(2e-5, 0.0, -1e-5);
  s.sensor_misalignment_rad = Eigen::Vector3d(DegToRad(0.3), DegToRad(-0.2), 0.0);
  s.estimator_name = "model";
  s.seed = 42;
  s.time_limit_s = 300.0;
  ExpectSameRun(s);
}

// The fault management's decisions cross the link: a stuck-on thruster found by its valve
// test and closed, a dead cell excluded, a gyro bias step corrected or replaced.
TEST(SplitTest, FaultsAndTheFaultManagementsDecisionsAreTheSimulations) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  sim::Scenario turn;
  turn.time_limit_s = 100.0;  // detected within 10 s of the start (the fault management's tests)
  sim::Scenario hold;         // a gyro bias is measured from the Sun in hold
  hold.stop_at_success = false;
  hold.time_limit_s = 230.0;
  for (auto [s, f] :
       {std::pair{turn, Fault{Component::kThruster, 6, Kind::kStuckOn, 30.0}},
        std::pair{turn, Fault{Component::kCell, 2, Kind::kDead, 20.0}},
        std::pair{hold, Fault{Component::kGyro, 1, Kind::kBiasStep, 200.0, kInf, DegToRad(0.8)}}}) {
    SCOPED_TRACE(fault::ComponentName(f.component));
    s.faults.push_back(f);
    const Flown alone = FlyAlone(s);
    EXPECT_FALSE(alone.result.fdir_events.empty());
    ExpectSameRun(s);
  }
}

// A lunar orbit: the moving Sun, the eclipse, the Moon's and the Earth's reflected light
// and the onboard ephemeris's distance.
TEST(SplitTest, ALunarOrbitIsTheSimulations) {
  sim::Scenario s;
  s.orbit.central_body = "moon";
  s.orbit.onboard_sun_distance = true;
  s.orbit.true_anomaly_rad = DegToRad(226.0);  // sunset about 1,000 s in
  s.time_limit_s = 1500.0;
  s.stop_at_success = false;
  const Flown alone = FlyAlone(s);
  EXPECT_GT(alone.result.eclipse_s, 0.0);
  EXPECT_GT(alone.result.max_albedo_current, 0.0);
  ExpectSameRun(s);
}

// A link that loses every command from cycle `from` on.
class LossyLink final : public FlightLink {
 public:
  LossyLink(std::shared_ptr<const sim::SpacecraftModel> model, std::uint32_t from)
      : inner_(std::move(model)), from_(from) {}
  std::optional<Command> Exchange(const Telemetry& telemetry) override {
    std::optional<Command> command = inner_.Exchange(telemetry);
    if (telemetry.cycle >= from_) return std::nullopt;
    return command;
  }

 private:
  InProcessLink inner_;
  std::uint32_t from_;
};

// Without commands no thruster fires: the fuel stops at what it was, and the estimate is
// unknown.
TEST(SplitTest, WithoutCommandsNoThrusterFires) {
  sim::Scenario s;
  s.time_limit_s = 60.0;
  LossyLink link(sim::BuildSpacecraftModel(s), 100);  // lost from 10 s on
  const Flown split = FlySplit(s, &link);
  ASSERT_EQ(split.trace.size(), 601U);
  const sim::TraceRow& at_10s = split.trace[100];
  EXPECT_GT(at_10s.fuel_kg, 0.0);  // the turn had begun
  for (std::size_t k = 101; k < split.trace.size(); ++k) {
    EXPECT_EQ(split.trace[k].fuel_kg, at_10s.fuel_kg);
    EXPECT_FALSE(split.trace[k].estimate_valid);
  }
  EXPECT_FALSE(split.result.success);
}

// The command's checks against the model.
TEST(SplitTest, ACommandFitsTheModelOnlyWithItsThrustersAndWithinTheCycle) {
  const auto model = sim::BuildSpacecraftModel(sim::Scenario{});
  Command c;
  c.thrusters = static_cast<std::uint8_t>(model->thrusters.size());
  EXPECT_TRUE(CommandFits(*model, c));
  c.on_time_s[3] = model->scenario.control.period_s;
  EXPECT_TRUE(CommandFits(*model, c));
  c.on_time_s[3] = std::nextafter(model->scenario.control.period_s, 1.0);
  EXPECT_FALSE(CommandFits(*model, c));
  c.on_time_s[3] = 0.0;
  c.thrusters = static_cast<std::uint8_t>(c.thrusters - 1);
  EXPECT_FALSE(CommandFits(*model, c));
}

}  // namespace
}  // namespace heliotrope::hil

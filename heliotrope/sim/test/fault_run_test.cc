// Injected faults in the loop (docs/faults.md): each kind reaches the reading, the gyro
// sample or the thrusters from its start and for its duration; until it starts the run is
// the fault-free one bit for bit; a stuck-on thruster burns fuel at its flow, controlled or not.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/fault/fault.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sim/cycle.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::sim {
namespace {

using fault::Component;
using fault::Fault;
using fault::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

// What each cycle gave: the readings, the gyro's output, the true rate and the pulses.
struct Seen {
  double t_s;
  sensor::Currents currents;
  Eigen::Vector3d w_meas_B, w_true_B;
  Eigen::Vector3d sun_S;
  std::vector<dynamics::Pulse> pulses;
};

class Recorder final : public CycleObserver {
 public:
  bool Observe(const SpacecraftModel& /*model*/, const RunState& state, const Cycle& cycle) override {
    seen.push_back({cycle.t_s, cycle.reading.currents, state.w_meas_B, state.x.w_NB_B,
                    cycle.sun_S,
                    std::vector<dynamics::Pulse>(state.pulses.begin(),
                                                 state.pulses.begin() + state.n_pulses)});
    return false;
  }
  std::vector<Seen> seen;
};

struct Flown {
  RunResult result;
  std::vector<Seen> seen;
};

Flown Fly(const Scenario& s) {
  Recorder recorder;
  SimulationRun run(BuildSpacecraftModel(s));
  run.AddObserver(&recorder);
  while (run.Step()) {
  }
  return {run.Result(), recorder.seen};
}

// The default test turn, cut to its first 60 s (a faulty run need not succeed, and the
// estimator's fits of readings no direction explains are slow in a debug build), with the
// flight software's fault management off: these tests see what the plant does with a fault
// alone (fdir_run_test.cc, what the FDIR makes of it).
Scenario Short() {
  Scenario s;
  s.time_limit_s = 60.0;
  s.fdir.enabled = false;
  return s;
}

Scenario WithFault(Scenario s, const Fault& f) {
  s.faults.push_back(f);
  return s;
}

// Until the fault starts, the run is the fault-free one exactly; from then on the faulty cell
// reads what its kind says, and the other three what the sensor model gives.
TEST(FaultRunTest, ACellFaultActsFromItsStartAndOnItsCellAlone) {
  const Scenario base = Short();
  const Flown clean = Fly(base);
  const sensor::PyramidSensor sensor(base.sensor);
  const double i_max = base.sensor.i_max;
  for (const auto& [kind, value, expect] :
       {std::tuple{Kind::kDead, 0.0, 0.0}, std::tuple{Kind::kStuck, 0.4, 0.4 * i_max},
        std::tuple{Kind::kStuckMax, 0.0, i_max}}) {
    SCOPED_TRACE(fault::KindName(kind));
    const Flown faulty = Fly(WithFault(base, {Component::kCell, 3, kind, 20.0, kInf, value}));
    ASSERT_EQ(faulty.seen.size(), 601u);  // t = 0 … 60 s
    for (std::size_t k = 0; k < faulty.seen.size(); ++k) {
      const Seen& s = faulty.seen[k];
      if (s.t_s < 20.0) {
        ASSERT_EQ(s.currents, clean.seen[k].currents) << s.t_s;
        continue;
      }
      const sensor::Currents model = sensor::MeasureCurrents(sensor, s.sun_S);
      ASSERT_EQ(s.currents[2], expect) << s.t_s;
      for (int n : {0, 1, 3}) ASSERT_EQ(s.currents[n], model[n]) << s.t_s;
    }
  }
}

// A fault with a duration ends: afterwards the cell reads the model again.
TEST(FaultRunTest, AFaultWithADurationEnds) {
  const Scenario base = Short();
  const sensor::PyramidSensor sensor(base.sensor);
  const Flown faulty = Fly(WithFault(base, {Component::kCell, 1, Kind::kStuckMax, 5.0, 10.0}));
  int during = 0, after = 0;
  for (const Seen& s : faulty.seen) {
    const double model = sensor::MeasureCurrents(sensor, s.sun_S)[0];
    if (s.t_s >= 5.0 && s.t_s < 15.0) {
      during += s.currents[0] == base.sensor.i_max;
    } else {
      after += s.currents[0] == model;
    }
  }
  EXPECT_EQ(during, 100);  // the cycles from 5.0 to 14.9 s
  EXPECT_EQ(after, static_cast<int>(faulty.seen.size()) - 100);
}

// The gyro: a stuck axis repeats the output it had when it stuck; a bias step adds its value
// to the (ideal) gyro's true rate; axis 0 means all three.
TEST(FaultRunTest, GyroFaultsShowInItsOutput) {
  const Scenario base = Short();
  const Flown stuck = Fly(WithFault(base, {Component::kGyro, 2, Kind::kStuck, 30.0}));
  Eigen::Vector3d frozen = Eigen::Vector3d::Zero();
  for (const Seen& s : stuck.seen) {
    if (s.t_s < 30.0) {
      ASSERT_EQ(s.w_meas_B, s.w_true_B);  // the ideal gyro, sampled each cycle
      frozen = s.w_meas_B;
      continue;
    }
    ASSERT_EQ(s.w_meas_B.y(), frozen.y()) << s.t_s;
    ASSERT_EQ(s.w_meas_B.x(), s.w_true_B.x()) << s.t_s;
  }
  const double step = DegToRad(0.3);
  const Flown jumped = Fly(WithFault(base, {Component::kGyro, 0, Kind::kBiasStep, 30.0, kInf, step}));
  for (const Seen& s : jumped.seen) {
    const Eigen::Vector3d offset = s.w_meas_B - s.w_true_B;
    for (int axis = 0; axis < 3; ++axis) {
      ASSERT_NEAR(offset[axis], s.t_s < 30.0 ? 0.0 : step, 1e-15) << s.t_s;
    }
  }
}

// A stuck-on thruster on a torque-free body (control off): it fires through every cycle from
// its start, and the fuel is its flow F / (Isp g0) times the time it was on, in closed form.
TEST(FaultRunTest, AStuckOnThrusterBurnsItsFlowEvenWithControlOff) {
  Scenario s;
  s.control_enabled = false;
  s.time_limit_s = 60.0;
  s.w_NB_B.setZero();
  s.fdir.enabled = false;  // (it would close the valve: fdir_run_test.cc)
  const Flown flown = Fly(WithFault(s, {Component::kThruster, 5, Kind::kStuckOn, 10.0}));
  const dynamics::Thruster& t = s.thrusters[4];
  const double flow = t.thrust_n / (t.isp_s * dynamics::kStandardGravity);
  const double on_s = flown.result.sim_time_s - 10.0;
  EXPECT_NEAR(flown.result.fuel_kg, flow * on_s, 1e-12 * flow * on_s);
  EXPECT_GT(flown.result.final_rate_rad_s, 0.0);
  for (const Seen& seen : flown.seen) {
    ASSERT_EQ(seen.pulses.size(), seen.t_s < 10.0 ? 0u : 1u) << seen.t_s;
  }
  // At half its thrust: half the fuel.
  Scenario half = WithFault(s, {Component::kThruster, 5, Kind::kStuckOn, 10.0});
  half.faults.push_back({Component::kThruster, 5, Kind::kScale, 0.0, kInf, 0.5});
  EXPECT_NEAR(Fly(half).result.fuel_kg, 0.5 * flow * on_s, 1e-12 * flow * on_s);
}

// A stuck-off thruster never fires after its start, however the controller commands it.
TEST(FaultRunTest, AStuckOffThrusterNeverFires) {
  const Scenario base;
  const Flown clean = Fly(base);
  int fired = 0;
  for (const Seen& s : clean.seen) {
    for (const dynamics::Pulse& p : s.pulses) fired += p.thruster == 0;
  }
  ASSERT_GT(fired, 0);  // the test turn uses thruster 1
  const Flown faulty = Fly(WithFault(base, {Component::kThruster, 1, Kind::kStuckOff, 0.0}));
  for (const Seen& s : faulty.seen) {
    for (const dynamics::Pulse& p : s.pulses) ASSERT_NE(p.thruster, 0) << s.t_s;
  }
}

// A noisy cell draws its noise from the run's generator only while it acts: before its start
// the run is the fault-free one, and it is deterministic.
TEST(FaultRunTest, ANoisyCellIsDeterministicAndOnlyDrawsWhileItActs) {
  Scenario base = Short();
  base.sensor_errors.noise_sigma = 0.001;
  const Flown clean = Fly(base);
  const Scenario s = WithFault(base, {Component::kCell, 2, Kind::kNoisy, 50.0, kInf, 0.05});
  const Flown a = Fly(s), b = Fly(s);
  ASSERT_EQ(a.seen.size(), b.seen.size());
  double largest_change = 0.0;
  for (std::size_t k = 0; k < a.seen.size(); ++k) {
    ASSERT_EQ(a.seen[k].currents, b.seen[k].currents);
    if (a.seen[k].t_s < 50.0) {
      ASSERT_EQ(a.seen[k].currents, clean.seen[k].currents);
    } else if (k < clean.seen.size()) {
      largest_change = std::max(largest_change,
                                std::abs(a.seen[k].currents[1] - clean.seen[k].currents[1]));
    }
  }
  EXPECT_GT(largest_change, 0.02 * base.sensor.i_max);
}

TEST(FaultRunTest, TheScenarioRefusesAFaultOnAComponentItLacks) {
  Scenario s;
  s.faults.push_back({Component::kThruster, 13, Kind::kStuckOn, 0.0});
  try {
    ValidateScenario(s);
    FAIL() << "accepted thruster 13 of 12";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.field(), "faults[1].index");
  }
}

}  // namespace
}  // namespace heliotrope::sim

// ValidateScenario is complete: what it passes runs, what the run would refuse it refuses
// first, naming the field.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Geometry>
#include <string>
#include <thread>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::sim {
namespace {

using testing::UniformReal;

// The field ValidateScenario names for `s`, or "" when it passes.
std::string RejectedField(const Scenario& s) {
  try {
    ValidateScenario(s);
  } catch (const ParameterError& e) {
    return e.field();
  }
  return {};
}

TEST(ValidateScenarioTest, AGyroSamplePeriodOfZeroIsRefused) {
  Scenario s;
  s.gyro.sample_period_s = 0.0;
  EXPECT_EQ(RejectedField(s), "gyro.sample_period_s");
}

TEST(ValidateScenarioTest, ANegativeFaceTiltIsRefused) {
  Scenario s;
  s.sensor.beta = -1.0;
  EXPECT_EQ(RejectedField(s), "sensor.beta");
}

TEST(ValidateScenarioTest, AnAsymmetricInertiaIsRefused) {
  Scenario s;
  s.inertia_kg_m2(0, 1) = 10.0;
  EXPECT_EQ(RejectedField(s), "inertia_kg_m2");
  s = Scenario{};
  Eigen::Matrix3d model = s.inertia_kg_m2;
  model(2, 0) = -5.0;
  s.model_inertia_kg_m2 = model;  // the controller's belief is checked too
  EXPECT_EQ(RejectedField(s), "inertia_kg_m2");
}

TEST(ValidateScenarioTest, AnUnknownEstimatorIsRefused) {
  Scenario s;
  s.estimator_name = "kalman";
  EXPECT_EQ(RejectedField(s), "estimator_name");
}

TEST(ValidateScenarioTest, ANegativeDampingIsRefused) {
  Scenario s;
  s.control.damping = -1.0;
  EXPECT_EQ(RejectedField(s), "control.damping");
}

TEST(ValidateScenarioTest, TheSensorMountAndTheModelThrustersAreChecked) {
  Scenario s;
  s.sensor_mount.R_BS(0, 0) = 0.5;
  EXPECT_EQ(RejectedField(s), "sensor_mount.R_BS");
  s = Scenario{};
  s.control.search_axis_B = -s.sensor_mount.R_BS.col(0);  // along the boresight
  EXPECT_EQ(RejectedField(s), "control.search_axis_B");
  s = Scenario{};
  s.model_thrusters = dynamics::CouplesLayout(5.0, 1.0, 0.5, 220.0);  // min on-time > period
  EXPECT_EQ(RejectedField(s), "thrusters.min_on_time_s");
}

rc::Gen<double> Real(double lo, double hi) { return UniformReal(lo, hi); }

// Draws every part a run builds from, each value in its range but for the one numbered
// `bad` (none when bad < 0), which is drawn from outside it; kept short.
class ArbitraryScenario {
 public:
  static constexpr int kFields = 15;
  explicit ArbitraryScenario(int bad) : bad_(bad) {}

  Scenario Draw() {
    Scenario s;
    s.time_limit_s = *Real(0.05, 0.5);
    s.control.period_s = *rc::gen::element(0.1, 0.05, 0.2);
    s.step_s = Pick(rc::gen::element(0.025, 0.05), rc::gen::element(0.0, 0.03, -0.1));
    s.gyro.sample_period_s = Pick(Real(0.01, 1.0), rc::gen::element(0.0, -1.0));
    s.gyro.arw_rad_sqrt_s = Pick(Real(0.0, 1e-4), Real(-1.0, -1e-9));
    s.sensor.beta = Pick(Real(0.2, 1.4), Real(-1.0, 0.0));
    s.sensor.alpha_m = Pick(Real(0.3, 1.5), Real(1.58, 3.0));
    s.sensor.eps_pr = Pick(Real(0.9, kHalfPi), Real(-0.5, 0.0));
    s.sensor_errors.noise_sigma = Pick(Real(0.0, 0.01), Real(-1.0, -1e-9));
    s.estimator_name = Pick(rc::gen::element<std::string>("paper", "model", "wls", "tracking"),
                            rc::gen::element<std::string>("kalman", ""));
    s.consistency_tolerance = Pick(Real(1e-4, 0.1), Real(-1.0, 0.0));
    s.inertia_kg_m2(0, 1) = s.inertia_kg_m2(1, 0) = *Real(-50.0, 50.0);
    s.inertia_kg_m2(0, 2) = Pick(rc::gen::just(0.0), Real(1.0, 50.0));  // asymmetric
    s.control.damping = Pick(Real(0.3, 3.0), Real(-1.0, 0.0));
    s.control.bandwidth_rad_s = Pick(Real(0.01, 1.0), Real(-1.0, 0.0));
    s.control.hysteresis = Pick(Real(0.0, 0.95), Real(1.0, 2.0));
    s.sensor_mount.R_BS(0, 0) += Pick(rc::gen::just(0.0), Real(0.01, 0.5));  // not a rotation
    const double min_on_s = Pick(Real(0.0, 0.025), Real(0.3, 1.0));
    s.thrusters = dynamics::CouplesLayout(*Real(0.5, 20.0), *Real(0.2, 3.0), min_on_s, 220.0);
    const double alpha = *Real(0.0, kPi), phi = *Real(0.0, kTwoPi);
    s.q_NB = AttitudeFromSunAngles(alpha, phi, s.sensor_mount.R_BS, s.sun_N);
    s.w_NB_B = Eigen::Vector3d(*Real(-0.05, 0.05), *Real(-0.05, 0.05), *Real(-0.05, 0.05));
    s.sensor_misalignment_rad = Eigen::Vector3d(*Real(-0.01, 0.01), 0.0, *Real(-0.01, 0.01));
    s.seed = *rc::gen::inRange<std::uint64_t>(0, 1000);
    return s;
  }

 private:
  template <typename T>
  T Pick(const rc::Gen<T>& good, const rc::Gen<T>& bad) {
    return *(field_++ == bad_ ? bad : good);
  }
  int bad_;
  int field_ = 0;
};

RC_GTEST_PROP(ValidateScenarioProperty, AScenarioThatValidatesRunsWithoutAParameterError, ()) {
  // Half the cases have every value in range, the others one out of range.
  const int bad = *rc::gen::inRange(-ArbitraryScenario::kFields, ArbitraryScenario::kFields);
  const Scenario s = ArbitraryScenario(bad).Draw();
  const std::string rejected = RejectedField(s);
  if (bad < 0) RC_ASSERT(rejected.empty());  // the draw is not vacuous: these must run
  if (!rejected.empty()) return;
  try {
    const RunResult r = RunSimulation(s);
    RC_ASSERT(r.sim_time_s <= s.time_limit_s);
  } catch (const ParameterError& e) {
    RC_FAIL(std::string("validated, then refused by the run: ") + e.what());
  }
}

// The model validates the scenario and its orbit once, before it builds the orbit's
// environment (which does not check the orbit again): an orbit that cannot be flown is
// still refused, naming its field, and a good one is built.
TEST(SpacecraftModelTest, AnOrbitThatCannotBeFlownIsRefused) {
  const auto refused = [](const Scenario& s) -> std::string {
    try {
      BuildSpacecraftModel(s);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return {};
  };
  Scenario s;
  s.orbit.central_body = "moon";
  s.time_limit_s = 600.0;
  EXPECT_EQ(refused(s), "");
  EXPECT_NE(BuildSpacecraftModel(s)->environment, nullptr);
  s.orbit.eccentricity = 2.0;
  EXPECT_EQ(refused(s), "orbit.eccentricity");
  EXPECT_EQ(RejectedField(s), "orbit.eccentricity");
  s.orbit.eccentricity = 0.0;
  s.orbit.semi_major_axis_km = 1700.0;  // inside the Moon
  EXPECT_EQ(refused(s), "orbit.semi_major_axis_km");
  s.orbit.semi_major_axis_km = 1837.4;
  s.orbit.central_body = "mars";
  EXPECT_EQ(refused(s), "orbit.central_body");
  s.orbit.central_body = "none";
  s.orbit.epoch_utc = "2023-08-21";
  EXPECT_EQ(refused(s), "orbit.epoch_utc");
}

TEST(SpacecraftModelTest, OneModelServesRunsOnSeveralThreadsAlike) {
  Scenario s;
  s.q_NB = AttitudeFromSunAngles(DegToRad(85.0), DegToRad(30.0), s.sensor_mount.R_BS, s.sun_N);
  s.estimator_name = "tracking";
  s.sensor_errors.noise_sigma = 1e-3;
  s.consistency_tolerance = 0.044;
  s.time_limit_s = 60.0;
  const RunResult alone = RunSimulation(s);
  const std::shared_ptr<const SpacecraftModel> model = BuildSpacecraftModel(s);
  std::vector<RunResult> results(4);
  std::vector<std::thread> threads;
  for (RunResult& result : results) {
    threads.emplace_back([&model, &result] {
      SimulationRun run(model);
      while (run.Step()) {
      }
      result = run.Result();
    });
  }
  for (std::thread& t : threads) t.join();
  for (const RunResult& r : results) {
    EXPECT_EQ(r.fuel_kg, alone.fuel_kg);
    EXPECT_EQ(r.sim_time_s, alone.sim_time_s);
    EXPECT_EQ(r.max_angle_err_rad, alone.max_angle_err_rad);
    EXPECT_EQ(r.final_pointing_err_rad, alone.final_pointing_err_rad);
    EXPECT_EQ(r.modes.size(), alone.modes.size());
  }
}

}  // namespace
}  // namespace heliotrope::sim

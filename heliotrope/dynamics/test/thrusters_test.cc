#include "heliotrope/dynamics/thrusters.h"

#include <gtest/gtest.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"

namespace heliotrope::dynamics {
namespace {

const RigidBody kBody(Eigen::Vector3d(700, 650, 550).asDiagonal());

TEST(ThrustersTest, DefaultLayoutIsSixPureCouples) {
  const ThrusterSet set(CouplesLayout(5.0, 1.0, 0.02, 220.0));
  EXPECT_EQ(set.size(), 12);
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {+1, -1}) {
      ASSERT_EQ(set.group(axis, sign).size(), 2u);
      EXPECT_DOUBLE_EQ(set.group_torque(axis, sign), 10.0);
      Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
      for (int k : set.group(axis, sign)) {
        force += set.thrusters()[static_cast<std::size_t>(k)].thrust_n *
                 set.thrusters()[static_cast<std::size_t>(k)].direction_B;
        torque += set.torque(k);
      }
      EXPECT_LT(force.norm(), 1e-15) << "a pure couple";
      EXPECT_NEAR(torque[axis], 10.0 * sign, 1e-15);
      EXPECT_NEAR(torque.norm(), 10.0, 1e-15);
    }
  }
}

// A pulse of thruster group +Y over [start, end] inside one 0.1 s cycle, from rest.
void CheckPulse(double start, double end, double step) {
  const ThrusterSet set(CouplesLayout(5.0, 1.0, 0.02, 220.0));
  std::vector<Pulse> pulses;
  for (int k : set.group(1, +1)) pulses.push_back({k, start, end});
  ThrusterTally tally;
  const BodyState x =
      PropagateCycle(kBody, set, BodyState{}, pulses, 0.1, step, Eigen::Vector3d::Zero(), &tally);
  const double on = end - start;
  EXPECT_NEAR(x.w_NB_B.y(), 10.0 * on / 650.0, 1e-12 * 10.0 * on / 650.0) << start << " " << end;
  EXPECT_NEAR(tally.impulse_n_s, 2 * 5.0 * on, 1e-12 * 10.0 * on);
  EXPECT_NEAR(tally.fuel_kg, 2 * 5.0 * on / (220.0 * kStandardGravity), 1e-12 * tally.fuel_kg);
  EXPECT_EQ(tally.pulses, 2);
  EXPECT_LT(std::abs(x.w_NB_B.x()) + std::abs(x.w_NB_B.z()), 1e-18);
}

TEST(ThrustersTest, ImpulseAndFuelAreExactForShortPulsesAndEdgesOffTheGrid) {
  CheckPulse(0.0, 0.0337, 0.1);      // shorter than a step
  CheckPulse(0.0123, 0.0789, 0.05);  // both edges off the 0.05 s grid
  CheckPulse(0.0, 0.1, 0.025);       // the whole cycle
  CheckPulse(0.049, 0.051, 0.05);    // straddling a step boundary
}

TEST(ThrustersTest, TorqueIsNotSmearedAcrossAStep) {
  // The same pulse integrated at two steps gives the same attitude to rounding, because the
  // step is split at the edges.
  const ThrusterSet set(CouplesLayout(5.0, 1.0, 0.02, 220.0));
  std::vector<Pulse> pulses;
  for (int k : set.group(2, -1)) pulses.push_back({k, 0.013, 0.071});
  BodyState a, b;
  a.w_NB_B = b.w_NB_B = Eigen::Vector3d(0.01, -0.02, 0.005);
  ThrusterTally ta, tb;
  a = PropagateCycle(kBody, set, a, pulses, 0.1, 0.1, Eigen::Vector3d::Zero(), &ta);
  b = PropagateCycle(kBody, set, b, pulses, 0.1, 0.01, Eigen::Vector3d::Zero(), &tb);
  EXPECT_LT((a.w_NB_B - b.w_NB_B).norm(), 1e-12);
  EXPECT_LT(a.q_NB.angularDistance(b.q_NB), 1e-12);
}

TEST(ThrustersTest, ALayoutWithoutSomeTorqueIsRejected) {
  auto layout = CouplesLayout(5.0, 1.0, 0.02, 220.0);
  layout.resize(10);  // drop the −Z couple
  try {
    ThrusterSet set(layout);
    FAIL();
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string(error.what()).find("-Z"), std::string::npos) << error.what();
  }
  layout = CouplesLayout(5.0, 1.0, 0.02, 220.0);
  layout[3].isp_s = 0.0;
  EXPECT_THROW(ThrusterSet{layout}, ParameterError);
  EXPECT_THROW(ThrusterSet{std::vector<Thruster>{}}, ParameterError);
}

}  // namespace
}  // namespace heliotrope::dynamics

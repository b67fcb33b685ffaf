// Named edge cases of the geometry and of the loop (the geometry's named angles and the loop's limits).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "heliotrope/control/cso_guidance.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope {
namespace {

const sensor::PyramidSensor& Sensor() {
  static const sensor::PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  return sensor;
}

// Every estimator gives a unit, finite vector and, where the recovery is exact, the truth.
void ExpectAllEstimate(const Eigen::Vector3d& sun, double tolerance_rad) {
  const sensor::Currents i = sensor::MeasureCurrents(Sensor(), sun);
  for (std::string_view name : estimation::EstimatorNames()) {
    const estimation::SunEstimate e = estimation::MakeEstimator(name, Sensor())->Estimate(i);
    ASSERT_TRUE(e.ok()) << name;
    EXPECT_NEAR(e.sun_S.norm(), 1.0, 1e-12) << name;
    if (name != "wls") {
      EXPECT_LE(AngleBetween(e.sun_S, sun), tolerance_rad) << name;
    }
  }
}

TEST(EdgeCasesTest, SunOnTheBoresight) {
  const sensor::Currents i = sensor::MeasureCurrents(Sensor(), Eigen::Vector3d::UnitX());
  for (double c : i) EXPECT_NEAR(c, Sensor().cos_beta(), 1e-15);  // four equal currents
  ExpectAllEstimate(Eigen::Vector3d::UnitX(), 1e-12);
}

TEST(EdgeCasesTest, SunOnEachFaceNormal) {
  for (const Eigen::Vector3d& n : Sensor().normals()) {
    const sensor::Currents i = sensor::MeasureCurrents(Sensor(), n);
    EXPECT_NEAR(*std::max_element(i.begin(), i.end()), 1.0, 1e-15);
    ExpectAllEstimate(n, 1e-9);
  }
}

TEST(EdgeCasesTest, SunAtAlphaM) {
  // K is 1 at α_M exactly and continuous across it; recovery with 3 faces stays exact.
  const double alpha_m = Sensor().params().alpha_m;
  const Eigen::Vector3d sun = SunFromAngles(alpha_m, 0.0);
  EXPECT_EQ(Sensor().IlluminationFromCosAlpha(sun.x()), 1.0);
  ExpectAllEstimate(sun, 1e-9);
}

TEST(EdgeCasesTest, FaceExactlyAtTheCutOff) {
  // On the ε_PR boundary (ε = ε_PR) a face gives no current, just inside it does.
  const double eps = Sensor().params().eps_pr;
  for (int face = 0; face < 4; ++face) {
    // A direction at incidence ε_PR to this face, in the plane of its normal and the boresight.
    const Eigen::Vector3d n = Sensor().normals()[static_cast<std::size_t>(face)];
    const Eigen::Vector3d axis = n.cross(Eigen::Vector3d::UnitX()).normalized();
    const Eigen::Vector3d on = Eigen::AngleAxisd(eps, axis) * n;
    const Eigen::Vector3d inside = Eigen::AngleAxisd(eps - 1e-6, axis) * n;
    EXPECT_LT(sensor::MeasureCurrents(Sensor(), on)[static_cast<std::size_t>(face)], 1e-9) << face;
    EXPECT_GT(sensor::MeasureCurrents(Sensor(), inside)[static_cast<std::size_t>(face)], 0.0)
        << face;
  }
}

TEST(EdgeCasesTest, SunAtExactlyNinetyDegrees) {
  // Through the sun-vector path, not MeasureCurrentsAt (which returns zeros for α ≥ 90°
  // before the model runs): SunFromAngles(π/2, φ) has X = cos(π/2) = 6.1e-17 > 0, and the
  // faces towards the Sun have cos ε = sin β cos(φ − φ_face) well above cos ε_PR, so only the
  // horizon cut-off (K = 0 for X ≤ cos 90° as the double computes it) can make them dark.
  // Just inside the horizon the same faces are lit, with currents that fall continuously to
  // zero: K ≈ (1 + tan β tan α_M) δ / tan β at α = 90° − δ.
  const double tan_beta = std::tan(Sensor().params().beta);
  const double k_numerator = 1.0 + tan_beta * std::tan(Sensor().params().alpha_m);
  for (double phi_deg : {0.0, 30.0, 45.0, 200.0}) {
    const double phi = DegToRad(phi_deg);
    const Eigen::Vector3d at = SunFromAngles(kHalfPi, phi);
    ASSERT_GT(at.x(), 0.0);
    const sensor::Currents i = sensor::MeasureCurrents(Sensor(), at);
    for (double c : i) EXPECT_EQ(c, 0.0) << phi_deg;
    for (const Eigen::Vector3d& horizon : {Eigen::Vector3d(0.0, std::cos(phi), std::sin(phi)),
                                           Eigen::Vector3d(-at.x(), at.y(), at.z())}) {
      for (double c : sensor::MeasureCurrents(Sensor(), horizon)) EXPECT_EQ(c, 0.0) << phi_deg;
    }
    for (std::string_view name : estimation::EstimatorNames()) {
      EXPECT_EQ(estimation::MakeEstimator(name, Sensor())->Estimate(i).status,
                estimation::EstimateStatus::kNoSun)
          << name;
    }
    const double delta = 1e-6;
    const Eigen::Vector3d inside = SunFromAngles(kHalfPi - delta, phi);
    const sensor::Currents lit = sensor::MeasureCurrents(Sensor(), inside);
    const double k = k_numerator * delta / tan_beta;  // to O(δ²)
    for (std::size_t n = 0; n < 4; ++n) {
      const double cos_eps = inside.dot(Sensor().normals()[n]);
      if (cos_eps > Sensor().cos_eps_pr()) {
        EXPECT_NEAR(lit[n], k * cos_eps, 1e-5 * k) << phi_deg << " face " << n;
      } else {
        EXPECT_EQ(lit[n], 0.0) << phi_deg << " face " << n;
      }
    }
    EXPECT_GT(*std::max_element(lit.begin(), lit.end()), 0.0) << phi_deg;
  }
}

TEST(EdgeCasesTest, CurrentsExactlyAtImax) {
  for (std::string_view name : estimation::EstimatorNames()) {
    const auto e = estimation::MakeEstimator(name, Sensor())->Estimate({1.0, 0.0, 0.0, 0.0});
    EXPECT_TRUE(e.ok()) << name;
    EXPECT_TRUE(e.sun_S.allFinite()) << name;
    const auto all = estimation::MakeEstimator(name, Sensor())->Estimate({1.0, 1.0, 1.0, 1.0});
    EXPECT_NEAR(all.sun_S.norm(), 1.0, 1e-12) << name;
  }
}

TEST(EdgeCasesTest, TurnNearOneEightyDegrees) {
  // Guidance stays finite and turns the right way with the Sun almost opposite the target.
  const Eigen::Vector3d target(0, 0, -1);
  const Eigen::Vector3d sun = Eigen::Vector3d(1e-6, 0, 1).normalized();
  const control::CsoError e = control::ComputeCsoError(sun, target);
  EXPECT_TRUE(e.sigma.allFinite());
  EXPECT_NEAR(e.alpha_c, kPi, 1e-5);
  EXPECT_LE(e.sigma.norm(), 1.0 + 1e-12);
}

TEST(EdgeCasesTest, RatesAtTheDispersionLimitAreDampedAndTheRunSucceeds) {
  sim::Scenario s;
  s.q_NB = sim::AttitudeFromSunAngles(DegToRad(40.0), DegToRad(100.0), s.sensor_mount.R_BS, s.sun_N);
  s.w_NB_B = Eigen::Vector3d::Constant(DegToRad(1.0));  // every axis at ±rate_max
  const sim::RunResult r = sim::RunSimulation(s);
  EXPECT_TRUE(r.success);
  ASSERT_FALSE(r.modes.empty());
  EXPECT_EQ(r.modes.front().mode, control::Mode::kRateDamping);
}

TEST(EdgeCasesTest, MinimumOnTimeEqualToTheControlPeriod) {
  // The largest minimum on-time allowed: every pulse is a whole cycle. The run is accepted
  // and holds the Sun, limit-cycling within the minimum impulse bit, which no relay can go
  // below: Δω = 2 F L t_min / J per axis (0.104 deg/s about z, twice the 0.05 deg/s success
  // bound, so whether the success window ever completes depends on the cycle's phase).
  sim::Scenario s;  // the test turn of `heliotrope simulate`
  s.q_NB = sim::AttitudeFromSunAngles(DegToRad(85.0), DegToRad(30.0), s.sensor_mount.R_BS, s.sun_N);
  s.w_NB_B = Eigen::Vector3d(DegToRad(0.05), DegToRad(-0.03), DegToRad(0.02));
  for (auto& t : s.thrusters) t.min_on_time_s = s.control.period_s;
  const sim::RunResult r = sim::RunSimulation(s);
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_TRUE(std::isfinite(r.fuel_kg));
  EXPECT_LT(r.final_pointing_err_rad, s.success.angle_rad);
  const double bit_z = 2.0 * 5.0 * 1.0 * s.control.period_s / s.inertia_kg_m2(2, 2);
  EXPECT_LE(r.final_rate_rad_s, bit_z);
  EXPECT_GT(r.pulses, 0);
  // One step longer than the period is refused, naming the key.
  for (auto& t : s.thrusters) t.min_on_time_s = s.control.period_s + 1e-9;
  EXPECT_THROW(sim::RunSimulation(s), ParameterError);
}

TEST(EdgeCasesTest, AStateThatOverflowsEndsTheRunAsAFailureWithItsReason) {
  // A finite but absurd torque: ω overflows in the first cycles. The run stops, says why,
  // and keeps the last finite state; nothing it reports is NaN.
  sim::Scenario s;
  s.disturbance_B = Eigen::Vector3d(1e305, 0.0, 0.0);
  const sim::RunResult r = sim::RunSimulation(s);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure.find("non-finite"), std::string::npos) << r.failure;
  for (double v : {r.fuel_kg, r.final_pointing_err_rad, r.final_rate_rad_s, r.sim_time_s,
                   r.max_alpha_err_rad, r.max_angle_err_rad}) {
    EXPECT_TRUE(std::isfinite(v));
  }
  EXPECT_LT(r.sim_time_s, 1.0);
  // 300 N·m, thirty times what a couple gives: the rate runs away, and the run stops once
  // it turns more than 1 rad per step, which RK4 no longer follows.
  s.disturbance_B = Eigen::Vector3d(300.0, 0.0, 0.0);
  const sim::RunResult away = sim::RunSimulation(s);
  EXPECT_FALSE(away.success);
  EXPECT_NE(away.failure.find("diverged"), std::string::npos) << away.failure;
  EXPECT_LE(away.final_rate_rad_s, 1.0 / s.step_s);
  EXPECT_LT(away.sim_time_s, 60.0);
  s.disturbance_B = Eigen::Vector3d(1e-3, 0.0, 0.0);  // a real one leaves no failure
  EXPECT_TRUE(sim::RunSimulation(s).failure.empty());
}

}  // namespace
}  // namespace heliotrope

// The Moon's and the Earth's reflected light in the loop (docs/albedo.md): the cells read the
// direct currents plus ReflectedCurrents of the true geometry, scaled to the Sun's distance;
// albedo.enabled false, a zero reflectance and no orbit add nothing; the figures reach the
// result and the trace.

#include <gtest/gtest.h>

#include <optional>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "heliotrope/environment/albedo.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sim/cycle.h"
#include "heliotrope/sim/run.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::sim {
namespace {

// The default 100 km polar lunar orbit, the flight software reading the currents as they come
// (no rescaling by the Sun's distance, so that what the estimator is handed is what the
// cells gave), an ideal sensor, and the run not stopped at success: it flies through the
// terminator and into the shadow.
Scenario LunarTurn() {
  Scenario s;
  s.orbit.central_body = "moon";
  s.orbit.onboard_sun_distance = false;
  s.orbit.true_anomaly_rad = DegToRad(226.0);  // sunset about 1,000 s in
  s.time_limit_s = 1800.0;
  s.stop_at_success = false;
  return s;
}

// What one cycle gave the estimator, and the truth behind it.
struct Sensed {
  double t_s;
  Eigen::Quaterniond q_NB;
  sensor::Currents read, albedo;
  environment::SunSample sun;
};

class Recorder final : public CycleObserver {
 public:
  explicit Recorder(std::vector<Sensed>* out) : out_(out) {}
  bool Observe(const SpacecraftModel& /*model*/, const RunState& state,
               const Cycle& cycle) override {
    out_->push_back({cycle.t_s, state.x.q_NB, cycle.reading.currents, cycle.albedo, cycle.sun});
    return false;
  }

 private:
  std::vector<Sensed>* out_;
};

struct Flown {
  RunResult result;
  std::vector<TraceRow> rows;
  std::vector<Sensed> sensed;
};

Flown Fly(const Scenario& s) {
  Flown flown;
  SimulationRun run(BuildSpacecraftModel(s), [&](const TraceRow& row) { flown.rows.push_back(row); });
  Recorder recorder(&flown.sensed);
  run.AddObserver(&recorder);
  while (run.Step()) {
  }
  flown.result = run.Result();
  return flown;
}

// Every cycle: the reading is the direct currents (MeasureCurrents of the true Sun, times the
// irradiance scale) plus the reflected light; that light, integrated every cycle
// (albedo.update_deg = 0), is the Moon's ReflectedCurrents at the cycle's true geometry
// (the body's and the Sun's directions in S from the attitude and the environment), over the
// Sun's distance squared, plus the Earth's where it is above the Moon's limb.
TEST(AlbedoRunTest, TheCellsReadTheDirectPlusTheMoonsReflectedLight) {
  Scenario s = LunarTurn();
  s.albedo.update_rad = 0.0;
  s.albedo.earth = 0.0;  // the Moon's alone, for a comparison term by term
  const Flown flown = Fly(s);
  const sensor::PyramidSensor sensor(s.sensor);
  const Eigen::Matrix3d R_SB = s.sensor_mount.R_BS.transpose();
  int lit_cycles = 0, fully_lit = 0, partly_lit = 0;
  for (std::size_t i = 0; i < flown.sensed.size(); i += 20) {
    const Sensed& c = flown.sensed[i];
    const Eigen::Vector3d sun_S = R_SB * (c.q_NB.conjugate() * c.sun.sun_N);
    const Eigen::Vector3d moon_S = R_SB * (c.q_NB.conjugate() * c.sun.moon_km);
    ASSERT_NEAR(c.sun.moon_km.norm(), c.sun.r_N_km.norm(), 1e-9);
    const environment::AlbedoView view = environment::MakeAlbedoView(
        moon_S, sun_S, environment::kMoonRadiusKm, c.sun.moon_km.norm());
    // Where the circular orbit's table serves (fully lit, or the Sun near the boresight; a
    // table of the same R/d: its nodes are the model's to rounding), the table; else the
    // integration.
    const std::optional<sensor::Currents> looked_up =
        environment::SharedReflectedLightTable(sensor, view.sin_angular_radius)->Currents(view, 0.12);
    const sensor::Currents expected =
        looked_up.value_or(environment::ReflectedCurrents(sensor, view, 0.12));
    ++(environment::FullyLit(view) ? fully_lit : partly_lit);
    const sensor::Currents direct = sensor::MeasureCurrents(sensor, sun_S);
    const double d2 = c.sun.distance_au * c.sun.distance_au;
    for (int n = 0; n < 4; ++n) {
      ASSERT_NEAR(c.albedo[n], expected[n] / d2, 1e-14) << "t = " << c.t_s << " cell " << n + 1;
      ASSERT_NEAR(c.read[n], direct[n] * c.sun.fraction / d2 + c.albedo[n], 1e-15)
          << "t = " << c.t_s;
    }
    if (*std::max_element(c.albedo.begin(), c.albedo.end()) > 1e-3) ++lit_cycles;
  }
  // The orbit crosses the lit Moon into its shadow: both are flown.
  EXPECT_GT(lit_cycles, 50);
  EXPECT_GT(fully_lit, 10);
  EXPECT_GT(partly_lit, 10);
  EXPECT_GT(flown.result.eclipse_s, 0.0);
  double largest = 0.0;
  for (const TraceRow& row : flown.rows) {
    for (double a : row.albedo) largest = std::max(largest, a);
  }
  EXPECT_EQ(flown.result.max_albedo_current, largest);
  // From 100 km the lit Moon gives a cell some percent of I_max: ρ (0.12) times most of it.
  EXPECT_GT(largest, 0.01);
  EXPECT_LT(largest, 0.12);
}

// The trace's view of the cycle (what the replay draws): the currents the cells read (with
// this run's flight software they are what the estimator gets), the Moon's and the Earth's
// directions in B from the environment's positions and the attitude, the Moon's disc from
// 100 km (asin(R / (R + 100 km)), 71.0°), and in the shadow the Sun behind that disc; a
// thruster fires in a cycle exactly when the fuel used grows over it.
TEST(AlbedoRunTest, TheTraceHoldsTheCurrentsTheBodiesInViewAndTheFiringThrusters) {
  const Flown flown = Fly(LunarTurn());
  ASSERT_EQ(flown.rows.size(), flown.sensed.size());
  int dark = 0, fired = 0;
  for (std::size_t i = 0; i < flown.rows.size(); ++i) {
    const TraceRow& row = flown.rows[i];
    const Sensed& c = flown.sensed[i];
    for (int n = 0; n < 4; ++n) ASSERT_EQ(row.currents[n], c.read[n]) << "t = " << c.t_s;
    const Eigen::Vector3d moon_B = c.q_NB.conjugate() * c.sun.moon_km.normalized();
    const Eigen::Vector3d earth_B = c.q_NB.conjugate() * c.sun.earth_km.normalized();
    ASSERT_LT((row.moon_B - moon_B).norm(), 1e-12) << "t = " << c.t_s;
    ASSERT_LT((row.earth_B - earth_B).norm(), 1e-12) << "t = " << c.t_s;
    ASSERT_NEAR(RadToDeg(row.moon_radius_rad), 71.0, 0.05);
    ASSERT_NEAR(std::sin(row.earth_radius_rad) * c.sun.earth_km.norm(), environment::kEarthRadiusKm,
                1e-6);
    if (row.sun_fraction == 0.0) {
      ++dark;
      EXPECT_LT(std::acos(row.sun_B.dot(row.moon_B)), row.moon_radius_rad) << "t = " << c.t_s;
    }
    if (i + 1 < flown.rows.size()) {
      const bool used = flown.rows[i + 1].fuel_kg > row.fuel_kg;
      ASSERT_EQ(row.thrusters_on != 0, used) << "t = " << c.t_s;
      fired += used ? 1 : 0;
    }
  }
  EXPECT_GT(dark, 100);
  EXPECT_GT(fired, 10);
}

// The Earth adds its light only where it is above the Moon's limb; the difference it makes
// is at most ρ_E (R_E / d)² (6e-5 I_max from the Moon), and it is there on some cycle.
TEST(AlbedoRunTest, TheEarthAddsLittleAndOnlyAboveTheLimb) {
  Scenario s = LunarTurn();
  s.albedo.update_rad = 0.0;
  const Flown both = Fly(s);
  s.albedo.earth = 0.0;
  const Flown moon = Fly(s);
  ASSERT_EQ(both.sensed.size(), moon.sensed.size());
  double largest = 0.0;
  int differ = 0;
  for (std::size_t i = 0; i < both.sensed.size(); ++i) {
    const Sensed& a = both.sensed[i];
    // The run is the same until the Earth's light first changes an estimate; compare only
    // cycles at the same attitude.
    if (!a.q_NB.coeffs().isApprox(moon.sensed[i].q_NB.coeffs(), 0.0)) break;
    const double earth_km = a.sun.earth_km.norm(), moon_km = a.sun.moon_km.norm();
    const bool below_limb = AngleBetween(a.sun.earth_km, a.sun.moon_km) <
                              std::asin(environment::kMoonRadiusKm / moon_km) -
                                  std::asin(environment::kEarthRadiusKm / earth_km);
    for (int n = 0; n < 4; ++n) {
      const double earth = a.albedo[n] - moon.sensed[i].albedo[n];
      ASSERT_GE(earth, -1e-18);
      largest = std::max(largest, earth);
      if (below_limb) {
        ASSERT_EQ(earth, 0.0) << "t = " << a.t_s;
      }
      if (earth > 0.0) ++differ;
    }
  }
  const double k = environment::kEarthRadiusKm / 384400.0;
  EXPECT_GT(differ, 0);
  EXPECT_LT(largest, 0.30 * k * k * 1.3);
}

// albedo.enabled false, zero reflectances and no orbit: no reflected light anywhere, and the
// first two fly exactly the same run.
TEST(AlbedoRunTest, DisabledOrDarkBodiesOrNoOrbitAddNothing) {
  Scenario off = LunarTurn();
  off.albedo.enabled = false;
  Scenario dark = LunarTurn();
  dark.albedo.moon = dark.albedo.earth = 0.0;
  const Flown a = Fly(off), b = Fly(dark), c = Fly(Scenario{});
  for (const Flown* f : {&a, &b, &c}) {
    EXPECT_EQ(f->result.max_albedo_current, 0.0);
    for (const TraceRow& row : f->rows) {
      for (double v : row.albedo) ASSERT_EQ(v, 0.0);
    }
  }
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(a.result.fuel_kg, b.result.fuel_kg);
  EXPECT_EQ(a.rows.back().q_NB.coeffs(), b.rows.back().q_NB.coeffs());
  // And with albedo the same orbit reads differently: the light does reach the estimator.
  const Flown on = Fly(LunarTurn());
  EXPECT_GT(on.result.max_albedo_current, 0.01);
}

// The reused computations (albedo.update_deg, 0.1° by default) stay within the error
// docs/albedo.md states for them, on a run that turns at up to a degree a second: the
// model's accuracy (1 % of the current or 1e-5 I_max) plus kReuseErrorPerDeg ρ per degree
// (and kSunOffsetErrorPerDeg2 ρ where the table's second grid served, the Sun within 1° of
// the boresight).
TEST(AlbedoRunTest, ReusingAnIntegrationStaysWithinTheModelsAccuracy) {
  Scenario s = LunarTurn();
  s.albedo.earth = 0.0;
  const Flown reused = Fly(s);
  long reused_cycles = 0, partly_lit_cycles = 0;
  const sensor::PyramidSensor sensor(s.sensor);
  const Eigen::Matrix3d R_SB = s.sensor_mount.R_BS.transpose();
  for (const Sensed& c : reused.sensed) {
    const Eigen::Vector3d sun_S = R_SB * (c.q_NB.conjugate() * c.sun.sun_N);
    const Eigen::Vector3d moon_S = R_SB * (c.q_NB.conjugate() * c.sun.moon_km);
    const environment::AlbedoView view = environment::MakeAlbedoView(
        moon_S, sun_S, environment::kMoonRadiusKm, c.sun.moon_km.norm());
    const sensor::Currents exact = environment::ReflectedCurrents(sensor, view, 0.12);
    const double d2 = c.sun.distance_au * c.sun.distance_au;
    for (int n = 0; n < 4; ++n) {
      const double truth = exact[n] / d2;
      const double off_boresight_deg = RadToDeg(AngleBetween(sun_S, Eigen::Vector3d::UnitX()));
      const double second_grid =
          off_boresight_deg <= RadToDeg(environment::kBoresightSunMaxRad)
              ? environment::kSunOffsetErrorPerDeg2 * 0.12 * off_boresight_deg * off_boresight_deg
              : 0.0;
      ASSERT_NEAR(c.albedo[n], truth,
                  std::max(0.01 * truth, 1e-5) + second_grid +
                      environment::kReuseErrorPerDeg * 0.12 * RadToDeg(s.albedo.update_rad))
          << "t = " << c.t_s << " cell " << n + 1;
    }
    // Where the table does not serve, a cycle either integrated (exactly ReflectedCurrents) or
    // reused an earlier computation.
    if (!environment::FullyLit(view) && RadToDeg(AngleBetween(sun_S, Eigen::Vector3d::UnitX())) > 1.0 &&
        exact != sensor::Currents{0.0, 0.0, 0.0, 0.0}) {
      ++partly_lit_cycles;
      if (c.albedo[0] != exact[0] / d2 || c.albedo[1] != exact[1] / d2) ++reused_cycles;
    }
  }
  // Most partly lit cycles reuse an integration (else the test would show nothing), and some
  // integrate.
  EXPECT_GT(reused_cycles, partly_lit_cycles / 2);
  EXPECT_LT(reused_cycles, partly_lit_cycles);
}

}  // namespace
}  // namespace heliotrope::sim

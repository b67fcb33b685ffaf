// The tracking estimator against independent truth: the Sun's path in S under a constant
// rate in closed form (a rotation by ω t about a fixed axis), the model estimator's snapshot.

#include "heliotrope/estimation/tracking_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/model_estimator.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::estimation {
namespace {

using sensor::PyramidSensor;

PyramidSensor DefaultSensor() { return PyramidSensor(sensor::DefaultPyramidSensorParams()); }

// The Sun in S at time t, for the body turning at a constant w_S: the Sun turns at −w_S, so
// it is s0 rotated by −|w_S| t about w_S (closed form, not stepped).
Eigen::Vector3d SunAt(const Eigen::Vector3d& s0, const Eigen::Vector3d& w_S, double t_s) {
  return Eigen::AngleAxisd(-w_S.norm() * t_s, w_S.normalized()) * s0;
}

struct Path {
  Eigen::Vector3d s0;   // the Sun at t = 0
  Eigen::Vector3d w_S;  // [rad/s]
};

// A cone about an axis 50° off the boresight, towards face 1, the Sun 35° from it: the Sun
// runs from α = 15° (a unique fit) out to α = 85° in front of face 1 (one lit face, an arc of
// fits), through the mirror band above α_gr and the shaded band above α_M, and back.
Path ConeThroughEveryBand(const PyramidSensor& sensor) {
  const double phi_face = Azimuth(sensor.normals()[0]);
  const Eigen::Vector3d axis = SunFromAngles(DegToRad(50.0), phi_face);
  return {SunFromAngles(DegToRad(15.0), phi_face), DegToRad(1.0) * axis};
}

TEST(TrackingEstimatorTest, WithAConstantRateAndAnExactGyroItFollowsTheTrueSunThroughATurn) {
  const PyramidSensor sensor = DefaultSensor();
  const TrackingEstimator tracking(sensor);
  const ModelEstimator snapshot(sensor);
  const Path path = ConeThroughEveryBand(sensor);
  const double dt_s = 0.1;
  EstimatorState state;
  double worst_rad = 0.0, worst_snapshot_rad = 0.0, max_alpha_rad = 0.0;
  int one_face = 0, ambiguous = 0;
  for (int k = 0; k <= 3600; ++k) {  // one full turn of the cone at 1°/s
    const Eigen::Vector3d truth = SunAt(path.s0, path.w_S, k * dt_s);
    const sensor::Currents i = sensor::MeasureCurrents(sensor, truth);
    const SunEstimate e = tracking.Update({i, path.w_S, dt_s}, &state);
    ASSERT_TRUE(e.ok()) << "cycle " << k;
    worst_rad = std::max(worst_rad, AngleBetween(e.sun_S, truth));
    const SunEstimate snap = snapshot.Estimate(i);
    worst_snapshot_rad = std::max(worst_snapshot_rad, AngleBetween(snap.sun_S, truth));
    one_face += snap.arc;
    ambiguous += !snap.arc && !snap.unique;
    max_alpha_rad = std::max(max_alpha_rad, OffBoresightAngle(truth));
  }
  // The path does cross what a snapshot cannot resolve.
  EXPECT_GT(one_face, 10);
  EXPECT_GT(ambiguous, 10);
  EXPECT_GT(worst_snapshot_rad, DegToRad(1.0));
  EXPECT_NEAR(RadToDeg(max_alpha_rad), 85.0, 1e-6);
  EXPECT_LT(worst_rad, 1e-9);
  EXPECT_EQ(state.resets, 1);  // started once, never lost the track
}

TEST(TrackingEstimatorTest, ReseedsFromTheSnapshotWhenTheSunIsReacquired) {
  const PyramidSensor sensor = DefaultSensor();
  const TrackingEstimator tracking(sensor);
  const ModelEstimator snapshot(sensor);
  const Path path = ConeThroughEveryBand(sensor);
  EstimatorState state;
  for (int k = 0; k < 50; ++k) {
    const sensor::Currents i = sensor::MeasureCurrents(sensor, SunAt(path.s0, path.w_S, k * 0.1));
    ASSERT_TRUE(tracking.Update({i, path.w_S, 0.1}, &state).ok());
  }
  ASSERT_TRUE(state.valid);
  // The cells go dark while the track says the Sun is well inside the field of view (α ≈ 20°
  // < α_gr): an eclipse, so the track coasts (kCoasting, still valid; the Sun leaving the
  // field is NoCoastWhenTheTrackIsNotWellInsideTheFieldOfView below).
  const SunEstimate lost = tracking.Update({{0.0, 0.0, 0.0, 0.0}, path.w_S, 0.1}, &state);
  EXPECT_EQ(lost.status, EstimateStatus::kCoasting);
  EXPECT_TRUE(state.valid);
  // It comes back elsewhere, in the mirror band (68°, 40°): whatever the old track predicts,
  // the new one starts from the snapshot's pick, exactly.
  const sensor::Currents back =
      sensor::MeasureCurrents(sensor, SunFromAngles(DegToRad(68.0), DegToRad(40.0)));
  const SunEstimate reseeded = tracking.Update({back, path.w_S, 0.1}, &state);
  const SunEstimate snap = snapshot.Estimate(back);
  ASSERT_TRUE(reseeded.ok());
  EXPECT_EQ(reseeded.sun_S, snap.sun_S);
  EXPECT_EQ(state.sun_S, snap.sun_S);
  EXPECT_TRUE(state.valid);
  EXPECT_EQ(state.resets, 2);
}

TEST(TrackingEstimatorTest, AnInconsistentReadingIsPassedOnAndDropsTheTrack) {
  const PyramidSensor sensor = DefaultSensor();
  const double tolerance = kDefaultConsistencyTolerance;
  const TrackingEstimator tracking(sensor, tolerance);
  EstimatorState state;
  const Eigen::Vector3d sun = SunFromAngles(DegToRad(30.0), DegToRad(20.0));
  const Eigen::Vector3d w_S = Eigen::Vector3d::Zero();
  ASSERT_TRUE(tracking.Update({sensor::MeasureCurrents(sensor, sun), w_S, 0.1}, &state).ok());
  // Opposite faces lit, the others dark: no direction gives it.
  const SunEstimate bad = tracking.Update({{0.3, 0.3, 0.0, 0.0}, w_S, 0.1}, &state);
  EXPECT_EQ(bad.status, EstimateStatus::kInconsistent);
  EXPECT_GT(bad.residual, tolerance);
  EXPECT_EQ(bad.sun_S, Eigen::Vector3d::UnitX());  // not steered by: the boresight
  EXPECT_FALSE(state.valid);
  // The next good reading restarts the track from its snapshot.
  const SunEstimate good =
      tracking.Update({sensor::MeasureCurrents(sensor, sun), w_S, 0.1}, &state);
  ASSERT_TRUE(good.ok());
  EXPECT_LT(AngleBetween(good.sun_S, sun), 1e-12);
  EXPECT_EQ(state.resets, 2);
}

TEST(TrackingEstimatorTest, TheRegistryBuildsItAndAReadingAloneIsTheSnapshot) {
  const PyramidSensor sensor = DefaultSensor();
  const auto made = MakeEstimator("tracking", sensor);
  const TrackingEstimator direct(sensor);
  const ModelEstimator snapshot(sensor);
  EXPECT_EQ(made->name(), "tracking");
  const Path path = ConeThroughEveryBand(sensor);
  EstimatorState a, b;
  for (int k = 0; k < 600; k += 7) {
    const sensor::Currents i = sensor::MeasureCurrents(sensor, SunAt(path.s0, path.w_S, k * 0.1));
    EXPECT_EQ(made->Estimate(i).sun_S, snapshot.Estimate(i).sun_S);
    EXPECT_EQ(made->Update({i, path.w_S, 0.7}, &a).sun_S,
              direct.Update({i, path.w_S, 0.7}, &b).sun_S);
  }
  // The snapshot estimators leave the state alone.
  EstimatorState untouched;
  const sensor::Currents i = sensor::MeasureCurrents(sensor, path.s0);
  MakeEstimator("paper", sensor)->Update({i, path.w_S, 0.1}, &untouched);
  EXPECT_FALSE(untouched.valid);
  EXPECT_EQ(untouched.resets, 0);
}

// Through a dark interval (an eclipse: all four currents zero) the track coasts on the gyro:
// against the closed-form rotation of the Sun in S it stays exact (an exact gyro), its status
// is kCoasting, and after the coasting limit the Sun is lost (no_sun, the track dropped).
TEST(TrackingEstimatorTest, ThroughADarkIntervalTheTrackCoastsOnTheGyroUntilItsLimit) {
  const PyramidSensor sensor = DefaultSensor();
  const double coast_max_s = 50.0;
  const TrackingEstimator tracking(sensor, kDefaultConsistencyTolerance, 0.08726646259971647,
                                   1e-9, coast_max_s);
  // A slow turn keeping the Sun within 10..40° of the boresight (α_gr = 60°).
  const Eigen::Vector3d s0 = SunFromAngles(DegToRad(25.0), DegToRad(40.0));
  const Eigen::Vector3d w_S = DegToRad(0.3) * Eigen::Vector3d(1.0, 0.2, -0.1).normalized();
  const double dt_s = 0.1;
  const sensor::Currents dark{0.0, 0.0, 0.0, 0.0};
  EstimatorState state;
  int coasted = 0;
  double worst_rad = 0.0;
  for (int k = 0; k <= 1200; ++k) {
    const Eigen::Vector3d truth = SunAt(s0, w_S, k * dt_s);
    ASSERT_LT(OffBoresightAngle(truth), sensor::AlphaGr(sensor.params().beta));
    const bool eclipse = k >= 100 && k < 900;  // dark from 10 s to 90 s
    const SunEstimate e =
        tracking.Update({eclipse ? dark : sensor::MeasureCurrents(sensor, truth), w_S, dt_s},
                        &state);
    ASSERT_TRUE(e.sun_S.allFinite());
    ASSERT_NEAR(e.sun_S.norm(), 1.0, 1e-12);
    if (!eclipse) {
      ASSERT_TRUE(e.ok()) << "cycle " << k;
      ASSERT_LT(AngleBetween(e.sun_S, truth), 1e-6) << "cycle " << k;
    } else if (e.status == EstimateStatus::kCoasting) {
      ++coasted;
      ASSERT_EQ(coasted, k - 99) << "a coast is one spell, from the first dark cycle";
      worst_rad = std::max(worst_rad, AngleBetween(e.sun_S, truth));
    } else {
      ASSERT_EQ(e.status, EstimateStatus::kNoSun) << "cycle " << k;
      ASSERT_FALSE(state.valid);
    }
  }
  // 50 s of coasting at 0.1 s, then the Sun lost for the 30 s left of the dark.
  EXPECT_NEAR(coasted, 500, 1);
  EXPECT_LT(worst_rad, 1e-9);
  EXPECT_EQ(StatusName(EstimateStatus::kCoasting), "coasting");
}

// With the track's Sun near the edge of the field of view (α > α_gr) darkness is the Sun
// leaving it: no coast, the Sun is lost at once, as without coasting.
TEST(TrackingEstimatorTest, NoCoastWhenTheTrackIsNotWellInsideTheFieldOfView) {
  const PyramidSensor sensor = DefaultSensor();
  const TrackingEstimator tracking(sensor);
  const Eigen::Vector3d sun = SunFromAngles(DegToRad(70.0), DegToRad(10.0));
  EstimatorState state;
  ASSERT_TRUE(tracking.Update({sensor::MeasureCurrents(sensor, sun), Eigen::Vector3d::Zero(), 0.1},
                              &state)
                  .ok());
  const SunEstimate e =
      tracking.Update({sensor::Currents{0, 0, 0, 0}, Eigen::Vector3d::Zero(), 0.1}, &state);
  EXPECT_EQ(e.status, EstimateStatus::kNoSun);
  EXPECT_FALSE(state.valid);
  EXPECT_THROW(TrackingEstimator(sensor, 0.044, 0.0873, 1e-9, 0.0), ParameterError);
}

}  // namespace
}  // namespace heliotrope::estimation

// The reflected light over one lunar orbit (docs/albedo.md, "Over an orbit"): zero in the
// shadow, the worst attitude never below hold and never above the bound ρ (R/a)², and small
// Sun-direction errors in hold.

#include "heliotrope/study/albedo_orbit.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::study {
namespace {

sim::Scenario Lunar() {
  sim::Scenario s;
  s.orbit.central_body = "moon";  // the default 100 km polar orbit
  return s;
}

TEST(AlbedoOrbitTest, ZeroInTheShadowAndBoundedByTheDiscsSize) {
  const AlbedoOrbitStudy study = StudyAlbedoOverOrbit(Lunar(), 300.0, 2);
  ASSERT_GT(study.points.size(), 20u);
  EXPECT_NEAR(study.period_s, 7067.5, 1.0);
  const double k = study.sin_angular_radius, bound = study.albedo * k * k;
  int shadow = 0, lit = 0;
  for (const AlbedoOrbitPoint& p : study.points) {
    const double hold = *std::max_element(p.hold.begin(), p.hold.end());
    EXPECT_LE(hold, p.hold_max);
    EXPECT_LE(p.hold_max, p.worst);
    // Every face's current is at most ρ/π × the disc's projected solid angle, π k².
    EXPECT_LE(p.worst, bound);
    if (p.sun_fraction == 0.0) {
      ++shadow;
      EXPECT_EQ(p.hold_max, 0.0) << "t = " << p.t_s;  // the visible disc is dark
    }
    if (p.worst > 0.01) ++lit;
    ASSERT_EQ(p.error_rad.size(), study.estimators.size());
    for (std::size_t e = 0; e < study.estimators.size(); ++e) {
      if (p.sun_fraction < 1.0) continue;
      // The Moon adds at most about 0.015 I_max to the faces in hold: the estimate stays
      // within a degree of the Sun on the boresight.
      EXPECT_GE(p.error_rad[e], 0.0) << study.estimators[e] << " t = " << p.t_s;
      EXPECT_LT(p.error_rad[e], DegToRad(1.0)) << study.estimators[e] << " t = " << p.t_s;
      EXPECT_EQ(p.error_threshold_rad[e], p.error_rad[e]);  // every face is lit above it
    }
  }
  EXPECT_GT(shadow, 3);
  EXPECT_GT(lit, 5);
}

TEST(AlbedoOrbitTest, RefusesNoOrbitAndABadStep) {
  EXPECT_THROW(StudyAlbedoOverOrbit(sim::Scenario{}, 30.0), ParameterError);
  EXPECT_THROW(StudyAlbedoOverOrbit(Lunar(), 0.0), ParameterError);
  EXPECT_THROW(StudyAlbedoOverOrbit(Lunar(), 1e6), ParameterError);
  EXPECT_THROW(StudyAlbedoOverOrbit(Lunar(), 30.0, 0), ParameterError);
  sim::Scenario eccentric = Lunar();
  eccentric.orbit.eccentricity = 0.01;
  EXPECT_THROW(StudyAlbedoOverOrbit(eccentric, 30.0), ParameterError);
}

}  // namespace
}  // namespace heliotrope::study

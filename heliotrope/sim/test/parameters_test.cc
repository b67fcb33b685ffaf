// The library's validators check the ranges of the parameter table: for every row with a
// range, a member set just beyond a bound (in SI) is refused by its struct's validator,
// which names the member, not the configuration key.

#include "heliotrope/sim/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/dynamics/gyro.h"
#include "heliotrope/sensor/sensor_mount.h"

namespace heliotrope::sim {
namespace {

// The validator of the members of `group` in `s`; null for groups only the configuration
// reads (the couples, the initial Sun angles, the campaign's keys).
std::function<void()> ValidatorOf(Group group, Settings& s) {
  switch (group) {
    case Group::kSensor:
      return [&s] { sensor::ValidatePyramidSensorParams(s.scenario.sensor); };
    case Group::kControl:
      return
          [&s] { control::ValidateControllerParams(s.scenario.control, s.scenario.sensor_mount); };
    case Group::kMount:
      return [&s] { sensor::ValidateSensorMount(s.scenario.sensor_mount); };
    case Group::kGyro:
      return [&s] { dynamics::ValidateGyroParams(s.scenario.gyro); };
    case Group::kDispersion:
      return [&s] { campaign::ValidateDispersion(s.dispersion); };
    case Group::kScenario:
    case Group::kSuccess:
    case Group::kFdir:
      return [&s] { ValidateScenario(s.scenario); };
    default:
      return nullptr;
  }
}

// Just beyond the bound `bound` (file units) on the side `sign`, in SI; at it if open.
double BeyondInSi(const Parameter& p, double bound, double sign, bool open) {
  const double file = open ? bound : bound + sign * 1e-6 * std::max(1.0, std::abs(bound));
  return file * p.unit.to_si;
}

TEST(ParametersTest, EveryDeclaredNumberBoundIsCheckedByItsValidatorNamingTheMember) {
  int checked = 0;
  for (const Parameter& p : Parameters()) {
    if (p.kind != Kind::kNumber && p.kind != Kind::kInt) continue;
    const Range& r = p.range;
    std::vector<double> bad;
    if (p.kind == Kind::kInt) {
      bad = {static_cast<double>(r.int_min - 1), static_cast<double>(r.int_max + 1)};
    } else {
      if (std::isfinite(r.min)) bad.push_back(BeyondInSi(p, r.min, -1.0, r.min_open));
      if (std::isfinite(r.max)) bad.push_back(BeyondInSi(p, r.max, +1.0, r.max_open));
      bad.push_back(std::nan(""));
    }
    for (double value : bad) {
      Settings s;
      const auto validate = ValidatorOf(p.group, s);
      if (!validate) continue;
      void* member = p.member(GroupObject(s, p.group));
      if (p.kind == Kind::kInt) {
        *static_cast<int*>(member) = static_cast<int>(value);
      } else {
        *static_cast<double*>(member) = value;
      }
      SCOPED_TRACE(std::string(p.key) + ": " + std::to_string(value));
      try {
        validate();
        ADD_FAILURE() << "accepted";
      } catch (const ParameterError& error) {
        const std::string prefix(p.group == Group::kSuccess ? "success."
                                 : p.group == Group::kFdir  ? "fdir."
                                                            : "");
        EXPECT_EQ(error.field(), prefix + std::string(p.field)) << error.what();
        EXPECT_NE(std::string(error.what()).find(p.unit.si == "-" ? "" : p.unit.si),
                  std::string::npos)
            << error.what();
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(ParametersTest, KeysAndMemberPathsAreUniqueAndFoundBack) {
  std::set<std::string> keys, paths;
  for (const Parameter& p : Parameters()) {
    EXPECT_TRUE(keys.insert(std::string(p.key)).second) << p.key;
    const std::string path = std::string(GroupPrefix(p.group)) + std::string(p.field);
    EXPECT_TRUE(paths.insert(path).second) << path;
    EXPECT_EQ(FindKey(p.key), &p);
    EXPECT_EQ(FindPath(path), &p) << path;
  }
  // The sensor mount is one row, whichever struct holds it.
  ASSERT_NE(FindKey("sensor.r_bs"), nullptr);
  EXPECT_EQ(FindKey("sensor.r_bs")->field, "R_BS");
}

TEST(ParametersTest, TheLibrarysDefaultEstimatorIsTheConfigurationsTracking) {
  EXPECT_EQ(Scenario{}.estimator_name, "tracking");
  EXPECT_NE(DefaultDocument().find("name = \"tracking\""), std::string::npos);
}

}  // namespace
}  // namespace heliotrope::sim

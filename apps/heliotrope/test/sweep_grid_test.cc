// The sweep's grid (apps/heliotrope/sweep_grid.h): ranges computed as START + i*STEP (never
// accumulated), lists, the Cartesian product, and the refusals, each naming what was given.

#include "apps/heliotrope/sweep_grid.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "heliotrope/io/config.h"

namespace heliotrope::cli {
namespace {

using Values = std::vector<std::string>;

// The message of the SweepError `argument` throws ("" if none).
std::string Refusal(const std::vector<std::string>& arguments) {
  try {
    ParseSweepGrid(arguments);
  } catch (const SweepError& error) {
    return error.what();
  }
  return "";
}

void ExpectRefused(const std::vector<std::string>& arguments,
                   const std::vector<std::string>& mentions) {
  const std::string message = Refusal(arguments);
  ASSERT_FALSE(message.empty()) << arguments.front();
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  for (const std::string& m : mentions) EXPECT_NE(message.find(m), std::string::npos) << message;
}

TEST(SweepGridTest, ARangeIncludesItsStopDespiteRounding) {
  const SweepAxis axis = ParseSweepKey("dispersion.rate_max_deg_s=0:1:0.1");
  ASSERT_EQ(axis.values.size(), 11u);
  EXPECT_EQ(axis.values.front(), "0");
  EXPECT_EQ(axis.values.back(), "1");
  // 3 * 0.1 is 0.30000000000000004 in doubles: each value is START + i*STEP, written so
  // that it reads back as exactly that double.
  EXPECT_EQ(axis.values[3], "0.30000000000000004");
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    EXPECT_EQ(std::stod(axis.values[i]), 0.0 + static_cast<double>(i) * 0.1) << i;
  }
}

TEST(SweepGridTest, ARangeStopsAtTheLastValueNotAboveStop) {
  EXPECT_EQ(ParseSweepKey("thrusters.thrust_n=1:10:4").values, (Values{"1", "5", "9"}));
  EXPECT_EQ(ParseSweepKey("thrusters.thrust_n=2:2:1").values, (Values{"2"}));
  EXPECT_EQ(ParseSweepKey("thrusters.thrust_n=1:10:1").values.size(), 10u);
}

TEST(SweepGridTest, ListsKeepTheirOrderAndNumbersAreWrittenShortest) {
  EXPECT_EQ(ParseSweepKey("thrusters.thrust_n=5,1.50,2e0").values, (Values{"5", "1.5", "2"}));
  EXPECT_EQ(ParseSweepKey("estimator.name=paper,model").values, (Values{"paper", "model"}));
  EXPECT_EQ(ParseSweepKey("dispersion.enabled=true,false").values, (Values{"true", "false"}));
}

TEST(SweepGridTest, AListOfStringsKeyTakesOneItemPerValueColonsAndAll) {
  const std::vector<SweepAxis> axes =
      ParseSweepGrid({"dispersion.fault_kinds=cell:dead,gyro:stuck", "fdir.enabled=true,false"});
  ASSERT_EQ(axes[0].values, (Values{"cell:dead", "gyro:stuck"}));
  const std::vector<Values> points = SweepPoints(axes);
  ASSERT_EQ(points.size(), 4u);
  const Values sets = PointSets(axes, points[3]);
  EXPECT_EQ(sets, (Values{"dispersion.fault_kinds=[\"gyro:stuck\"]", "fdir.enabled=false"}));
  EXPECT_EQ(PointFolder(3, axes, points[3]), "0003_fault_kinds=gyro_stuck_enabled=false");
  // What the point sets reads back as the one-item list.
  EXPECT_EQ(io::LoadConfig(std::nullopt, sets).dispersion.fault_kinds,
            (Values{"gyro:stuck"}));
}

TEST(SweepGridTest, TwoKeysGiveTheirProductTheLastFastest) {
  const std::vector<SweepAxis> axes =
      ParseSweepGrid({"thrusters.thrust_n=1,2", "dispersion.rate_max_deg_s=0:1:0.5"});
  const std::vector<Values> points = SweepPoints(axes);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0], (Values{"1", "0"}));
  EXPECT_EQ(points[2], (Values{"1", "1"}));
  EXPECT_EQ(points[3], (Values{"2", "0"}));
  EXPECT_EQ(PointSets(axes, points[4]),
            (Values{"thrusters.thrust_n=2", "dispersion.rate_max_deg_s=0.5"}));
  EXPECT_EQ(PointFolder(4, axes, points[4]), "0004_thrust_n=2_rate_max_deg_s=0.5");
}

TEST(SweepGridTest, AFolderNameHoldsOnlySafeCharacters) {
  const std::vector<SweepAxis> axes = ParseSweepGrid({"estimator.name=a/b,..x y"});
  EXPECT_EQ(PointFolder(0, axes, SweepPoints(axes)[0]), "0000_name=a_b");
  EXPECT_EQ(PointFolder(1, axes, SweepPoints(axes)[1]), "0001_name=..x_y");
}

TEST(SweepGridTest, TheDefinitionChangesWithAnyValue) {
  EXPECT_NE(SweepDefinition(ParseSweepGrid({"thrusters.thrust_n=1:3:1"})),
            SweepDefinition(ParseSweepGrid({"thrusters.thrust_n=1:3:0.5"})));
  EXPECT_EQ(SweepDefinition(ParseSweepGrid({"thrusters.thrust_n=1:3:1"})),
            SweepDefinition(ParseSweepGrid({"thrusters.thrust_n=1,2,3"})));
}

TEST(SweepGridTest, BadKeysAreRefusedNamingTheValueAndWhatIsAllowed) {
  ExpectRefused({"foo.bar=1:2:1"}, {"--key 'foo.bar=1:2:1'", "unknown key 'foo.bar'"});
  ExpectRefused({"thrusters.thrust_n"}, {"KEY=START:STOP:STEP", "KEY=v1,v2"});
  ExpectRefused({"thrusters.thrust_n=1:2:0"}, {"STEP 0", "STEP > 0"});
  ExpectRefused({"thrusters.thrust_n=1:2:-1"}, {"STEP -1", "STEP > 0"});
  ExpectRefused({"thrusters.thrust_n=3:2:1"}, {"STOP 2", "START 3"});
  ExpectRefused({"thrusters.thrust_n=1:x:1"}, {"STOP 'x' is not a number"});
  ExpectRefused({"thrusters.thrust_n=1:2"}, {"START:STOP:STEP"});
  ExpectRefused({"thrusters.thrust_n=0:1:0.0001"}, {"10001 points", "at most 1000"});
  ExpectRefused({"estimator.name=a:b:c"}, {"estimator.name is a string key", "v1,v2"});
  ExpectRefused({"dispersion.enabled=0:1:1"}, {"true/false key"});
  ExpectRefused({"thrusters.thrust_n=1,,2"}, {"an empty value"});
  ExpectRefused({"thrusters.thrust_n=1,1.0"}, {"1.0 is given twice"});
  ExpectRefused({"thrusters.thrust_n=1:2:1", "thrusters.thrust_n=3,4"},
                {"thrusters.thrust_n is already swept", "each key once"});
  ExpectRefused({"campaign.seed=1,2"}, {"--seed"});
  ExpectRefused({"sensor.alpha_m_deg=1:1000:1", "sensor.beta_deg=1:11:1", "thrusters.thrust_n=1,2"},
                {"22000 points", "at most 10000"});
  ExpectRefused({}, {"--key is required"});
}

}  // namespace
}  // namespace heliotrope::cli

// `heliotrope sweep` (docs/envelope.md) against `heliotrope campaign`: a point's cases and
// summary are exactly those of the campaign with its --set; an interrupted sweep resumed
// gives the same sweep.csv as one run through; the folder and the grid's refusals.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/heliotrope/test/cli_run.h"

namespace {

using namespace heliotrope::cli_test;

// Small and quick, with failures: a weak thruster and a short time limit.
const std::string kBase = "--cases 20 --seed 11 --threads 2 --set sim.time_limit_s=300";
const std::string kKey = "--key thrusters.thrust_n=0.5,5";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// cases.csv's rows without the header, sorted (rows are written in completion order).
std::vector<std::string> SortedRows(const fs::path& csv) {
  std::vector<std::string> rows = Lines(Slurp(csv));
  rows.erase(rows.begin());
  std::sort(rows.begin(), rows.end());
  return rows;
}

// summary.json without its timing, which differs from run to run.
nlohmann::json Untimed(const fs::path& json) {
  nlohmann::json summary = nlohmann::json::parse(Slurp(json));
  summary.erase("timing");
  return summary;
}

TEST(SweepTest, EachPointIsTheCampaignWithItsSet) {
  const fs::path dir = TempDir() / "envelope";
  const Result sweep = RunCli("sweep " + kKey + " " + kBase + " --out " + dir.string());
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  const std::vector<std::string> csv = Lines(Slurp(dir / "sweep.csv"));
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[0],
            "thrusters.thrust_n,cases,successes,success_rate,wilson_low,wilson_high,"
            "acquisition_median_s,acquisition_p99_s,fuel_median_kg,fuel_p99_kg,internal_failures");
  const nlohmann::json points = nlohmann::json::parse(Slurp(dir / "sweep.json")).at("points");
  ASSERT_EQ(points.size(), 2u);
  long failures = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string value = i == 0 ? "0.5" : "5";
    const fs::path alone = TempDir() / ("alone_" + value);
    const Result campaign = RunCli("campaign " + kBase + " --set thrusters.thrust_n=" + value +
                                   " --out " + alone.string());
    ASSERT_EQ(campaign.status, 0) << campaign.err;
    const fs::path point = dir / points[i].at("folder").get<std::string>();
    EXPECT_EQ(SortedRows(point / "cases.csv"), SortedRows(alone / "cases.csv")) << value;
    const nlohmann::json summary = Untimed(alone / "summary.json");
    EXPECT_EQ(Untimed(point / "summary.json"), summary) << value;
    const nlohmann::json& all = summary.at("all");
    EXPECT_EQ(points[i].at("successes"), all.at("successes"));
    EXPECT_EQ(points[i].at("success_rate"), all.at("success_rate"));
    EXPECT_EQ(points[i].at("wilson95"), all.at("wilson95"));
    EXPECT_EQ(points[i].at("fuel_median_kg"), all.at("fuel_kg").at("median"));
    EXPECT_EQ(csv[i + 1].rfind(value + ",20," + all.at("successes").dump() + ",", 0), 0u)
        << csv[i + 1];
    failures += 20 - all.at("successes").get<long>();
  }
  EXPECT_GT(failures, 0) << "the weak thruster should fail some cases, or the test proves little";
}

// The fault study's form (docs/envelope.md): one fault class per point, FDIR on and off. A
// point holds only its class's faults and equals the campaign with its one-item list.
TEST(SweepTest, AFaultClassPointIsTheCampaignWithThatClassAlone) {
  const fs::path dir = TempDir() / "faults";
  const std::string base =
      "--cases 6 --seed 3 --threads 2 --set sim.time_limit_s=300 --set "
      "dispersion.fault_probability=1 --set dispersion.fault_start_max_s=60";
  const Result sweep = RunCli(
      "sweep --key dispersion.fault_kinds=cell:dead,thruster:stuck_on --key "
      "fdir.enabled=true,false " +
      base + " --out " + dir.string());
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  const nlohmann::json points = nlohmann::json::parse(Slurp(dir / "sweep.json")).at("points");
  ASSERT_EQ(points.size(), 4u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string kind = i < 2 ? "cell:dead" : "thruster:stuck_on";
    EXPECT_EQ(points[i].at("values").at("dispersion.fault_kinds"), kind);
    const fs::path point = dir / points[i].at("folder").get<std::string>();
    const nlohmann::json by_fault = Untimed(point / "summary.json").at("by_fault");
    EXPECT_EQ(by_fault.at(kind).at("trials"), 6) << kind;
  }
  const fs::path alone = TempDir() / "alone_stuck_on";
  const Result campaign = RunCli("campaign " + base +
                                 " --set 'dispersion.fault_kinds=[\"thruster:stuck_on\"]' --set "
                                 "fdir.enabled=true --out " +
                                 alone.string());
  ASSERT_EQ(campaign.status, 0) << campaign.err;
  const fs::path point = dir / points[2].at("folder").get<std::string>();
  EXPECT_EQ(SortedRows(point / "cases.csv"), SortedRows(alone / "cases.csv"));
  EXPECT_EQ(Untimed(point / "summary.json"), Untimed(alone / "summary.json"));
}

TEST(SweepTest, AnInterruptedSweepResumedGivesTheSameSweepCsv) {
  const fs::path whole = TempDir() / "whole", resumed = TempDir() / "resumed";
  const std::string args = "sweep " + kKey + " " + kBase;
  ASSERT_EQ(RunCli(args + " --out " + whole.string()).status, 0);
  // Killed in the middle of the second point's cases, then resumed.
  const Result killed = RunCli(args + " --out " + resumed.string(),
                               "HELIOTROPE_TEST_SIGNAL_AT=campaign-row-written:KILL:30 ");
  EXPECT_NE(killed.status, 0);
  EXPECT_FALSE(fs::exists(resumed / "sweep.csv"));
  ExpectUsageError(args + " --out " + resumed.string(), {"sweep.txt exists", "--resume"});
  ExpectUsageError(
      "sweep --key thrusters.thrust_n=0.5,6 " + kBase + " --resume --out " + resumed.string(),
      {"--resume", "differ", "sweep.txt"});
  const Result again = RunCli(args + " --resume --out " + resumed.string());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("resuming: 10 cases done, 10 to run"), std::string::npos) << again.err;
  EXPECT_EQ(Slurp(resumed / "sweep.csv"), Slurp(whole / "sweep.csv"));
  // A finished sweep resumed runs nothing and writes the same again.
  ASSERT_EQ(RunCli(args + " --resume --out " + resumed.string()).status, 0);
  EXPECT_EQ(Slurp(resumed / "sweep.csv"), Slurp(whole / "sweep.csv"));
}

#ifdef HELIOTROPE_MPIRUN
TEST(SweepTest, TwoMpiRanksWriteTheSameSweepAsThreads) {
  const fs::path threads = TempDir() / "threads", ranks = TempDir() / "ranks";
  const std::string args = "sweep " + kKey + " " + kBase;
  ASSERT_EQ(RunCli(args + " --out " + threads.string()).status, 0);
  const std::string command = "ASAN_OPTIONS=detect_leaks=0 " + std::string(HELIOTROPE_MPIRUN) +
                              " --allow-run-as-root --oversubscribe -np 2 " + HELIOTROPE_CLI + " " +
                              args + " --out " + ranks.string() + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(Slurp(ranks / "sweep.csv"), Slurp(threads / "sweep.csv"));
}
#endif

TEST(SweepTest, BadGridsAreRefusedBeforeAnythingIsWritten) {
  const fs::path dir = TempDir() / "refused";
  const std::string out = " --cases 5 --out " + dir.string();
  ExpectUsageError("sweep --key foo.bar=1:2:1" + out, {"unknown key 'foo.bar'"});
  ExpectUsageError("sweep --key thrusters.thrust_n=1:2:0" + out, {"STEP 0", "STEP > 0"});
  ExpectUsageError("sweep --key thrusters.thrust_n=1,2 --key thrusters.thrust_n=3" + out,
                   {"already swept"});
  ExpectUsageError("sweep --key estimator.name=a:b:c" + out, {"string key"});
  // A value the configuration refuses, as its --set would be refused.
  ExpectUsageError("sweep --key thrusters.thrust_n=-1:1:1" + out,
                   {"--set 'thrusters.thrust_n=-1'", "thrust_n"});
  ExpectUsageError("sweep --cases 5 --out " + dir.string(), {"--key"});
  EXPECT_FALSE(fs::exists(dir));
}

TEST(SweepTest, TheReportDrawsTheEnvelopeOfEachSweep) {
  const fs::path grid = TempDir() / "grid", line = TempDir() / "line", report = TempDir() / "rep";
  ASSERT_EQ(RunCli("sweep --key thrusters.thrust_n=1,5 --key dispersion.rate_max_deg_s=1,2 "
                   "--cases 4 --threads 2 --out " +
                   grid.string())
                .status,
            0);
  ASSERT_EQ(
      RunCli("sweep --key thrusters.thrust_n=1:3:1 --cases 4 --threads 2 --out " + line.string())
          .status,
      0);
  ExpectUsageError(
      "report --cases 3 --sweep " + (TempDir() / "none").string() + " --out " + report.string(),
      {"--sweep", "no sweep.csv"});
  EXPECT_FALSE(fs::exists(report));
  const Result r = RunCli("report --cases 3 --threads 2 --sweep " + line.string() + " --sweep " +
                          grid.string() + " --out " + report.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Slurp(report / "envelope_1.csv"), Slurp(line / "sweep.csv"));
  EXPECT_EQ(Slurp(report / "envelope_2.csv"), Slurp(grid / "sweep.csv"));
  const nlohmann::json manifest = nlohmann::json::parse(Slurp(report / "manifest.json"));
  ASSERT_EQ(manifest.at("envelopes").size(), 2u);
  EXPECT_EQ(manifest.at("envelopes")[1].at("keys"), 2);
  EXPECT_NE(
      manifest.at("figures").at("envelope_1").get<std::string>().find("thrusters.thrust_n=1:3:1"),
      std::string::npos);
  for (const char* figure : {"envelope_1.png", "envelope_2.png", "envelope_2.svg"})
    EXPECT_TRUE(fs::exists(report / figure)) << figure;
  const std::string html = Slurp(report / "report.html");
  EXPECT_NE(html.find("Failure envelope"), std::string::npos);
}

}  // namespace

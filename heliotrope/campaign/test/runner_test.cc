#include "heliotrope/campaign/runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "heliotrope/campaign/summary.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/io/cases_csv.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::campaign {
namespace {

std::vector<std::string> Rows(int threads, const std::vector<long>& cases) {
  std::vector<CaseRecord> records;
  RunCases(sim::Scenario{}, DispersionParams{}, 9, cases, threads,
           [&](const CaseRecord& r) { records.push_back(r); });
  std::sort(records.begin(), records.end(),
            [](const CaseRecord& a, const CaseRecord& b) { return a.case_index < b.case_index; });
  std::vector<std::string> rows;
  for (const auto& r : records) rows.push_back(io::FormatCaseRow(r));
  return rows;
}

TEST(RunnerTest, ACaseThatCannotRunIsRecordedWithTheReason) {
  sim::Scenario base;
  base.step_s = 0.0;
  std::vector<CaseRecord> records;
  RunCases(base, DispersionParams{}, 9, {4}, 1, [&](const CaseRecord& r) { records.push_back(r); });
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].case_index, 4);
  EXPECT_FALSE(records[0].success);
  EXPECT_NE(records[0].failure.find("step_s"), std::string::npos) << records[0].failure;
}

TEST(RunnerTest, ResultsDoNotDependOnThreadsAndEachCaseRerunsAlone) {
  std::vector<long> cases(120);
  for (long k = 0; k < 120; ++k) cases[static_cast<std::size_t>(k)] = k;
  const auto one = Rows(1, cases);
  const auto two = Rows(2, cases);
  ASSERT_EQ(one.size(), 120u);
  EXPECT_EQ(one, two);
  for (long k : {0L, 57L, 119L}) {
    EXPECT_EQ(io::FormatCaseRow(RunCase(sim::Scenario{}, DispersionParams{}, 9, k)),
              one[static_cast<std::size_t>(k)]);
  }
}

TEST(RunnerTest, RowsReadBackExactly) {
  const CaseRecord r = RunCase(sim::Scenario{}, DispersionParams{}, 9, 4);
  std::string line = io::FormatCaseRow(r);
  line.pop_back();
  const auto back = io::ParseCaseRow(line);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(io::FormatCaseRow(*back), io::FormatCaseRow(r));
  EXPECT_FALSE(io::ParseCaseRow("1,2,true").has_value());
  EXPECT_FALSE(io::ParseCaseRow("1,9,true,,0,0,true,1,1,1,1,1,1,1,0,false,0,,,none,none")
                   .has_value());  // success needs a time
  EXPECT_FALSE(io::ParseCaseRow("1,9,maybe,3,0,0,true,1,1,1,1,1,1,1,0,false,0,,,none,none").has_value());
  EXPECT_FALSE(io::ParseCaseRow("-1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,,,none,none").has_value());
  // Nothing non-finite or out of its range reads back.
  EXPECT_TRUE(io::ParseCaseRow("1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,,,none,none").has_value());
  for (const char* bad :
       {"1,9,false,,nan,0,true,1,1,1,1,1,1,1,0,false,0,,,none,none",
        "1,9,false,,0,0,true,inf,1,1,1,1,1,1,0,false,0,,,none,none",
        "1,9,false,,0,0,true,181,1,1,1,1,1,1,0,false,0,,,none,none",
        "1,9,false,,0,-1,true,1,1,1,1,1,1,1,0,false,0,,,none,none",
        "1,9,false,,-0.5,0,true,1,1,1,1,1,1,1,0,false,0,,,none,none",
        "1,9,true,-inf,0,0,true,1,1,1,1,1,1,1,0,false,0,,,none,none",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,,,,none",
        "1,9,false,,0,0,true,1,1,1,1,1,1,-1e-300,0,false,0,,,none,none",
        // the detected column: fault::ParseDetectionLabels
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,,,none,", "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,,,none,bogus",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,,,none,cell2@-1",
        // the eclipse columns: a flag and a time >= 0
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,maybe,0,,",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,true,-1,,",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,true,nan,,", "1,9,false,,0,0,true,1,1,1,1,1,1,1,0",
        // the orbit's columns: both empty, or a phase 0..360 deg and a finite offset
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,12,",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,,5",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,361,5",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,-1,5",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,0,false,0,12,inf"}) {
    EXPECT_FALSE(io::ParseCaseRow(bad).has_value()) << bad;
  }
}

TEST(RunnerTest, InconsistentReadingsThenTheEclipseColumnsEndTheRowAndAreSummed) {
  CaseRecord r = RunCase(sim::Scenario{}, DispersionParams{}, 9, 4);
  r.inconsistent_readings = 17;
  r.eclipse_at_start = true;
  r.eclipse_s = 12.5;
  std::string line = io::FormatCaseRow(r);
  EXPECT_TRUE(line.ends_with(",17,true,12.5,,,none,none\n")) << line;
  line.pop_back();
  const auto back = io::ParseCaseRow(line);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->inconsistent_readings, 17);
  EXPECT_TRUE(back->eclipse_at_start);
  EXPECT_EQ(back->eclipse_s, 12.5);
  EXPECT_TRUE(std::string(io::kCasesHeader)
                  .ends_with(",inconsistent_readings,eclipse_at_start,eclipse_s,orbit_phase_deg,"
                             "epoch_offset_s,fault,detected"));
  // A row of the earlier format (14 fields, no count) and a count that is not one are refused.
  for (const char* bad :
       {"1,9,false,,0,0,true,1,1,1,1,1,1,1", "1,9,false,,0,0,true,1,1,1,1,1,1,1,-1",
        "1,9,false,,0,0,true,1,1,1,1,1,1,1,1.5", "1,9,false,,0,0,true,1,1,1,1,1,1,1,"}) {
    EXPECT_FALSE(io::ParseCaseRow(bad).has_value()) << bad;
  }
  std::vector<CaseRecord> records(4);
  for (long k = 0; k < 4; ++k) {
    records[static_cast<std::size_t>(k)].case_index = k;
    records[static_cast<std::size_t>(k)].inconsistent_readings = k % 2 == 1 ? 10 * k : 0;
  }
  const CampaignSummary s = Summarize(records);
  EXPECT_EQ(s.inconsistent_readings, 40);
  EXPECT_EQ(s.cases_with_inconsistent_readings, 2);
}

// With an orbit the record holds the case's drawn phase and start, exactly as its scenario has
// them, and they read back; without one both columns are empty.
TEST(RunnerTest, TheOrbitColumnsHoldTheCasesDrawnPhaseAndStart) {
  sim::Scenario base;
  base.orbit.central_body = "moon";
  DispersionParams d;
  d.epoch_window_s = 35.0 * 86400.0;
  std::vector<double> phases;
  for (long k = 0; k < 4; ++k) {
    const sim::Scenario s = MakeCase(base, d, 9, k);
    const CaseRecord r = MakeRecord(s, sim::RunResult{}, 9, k);
    ASSERT_TRUE(r.orbit_phase_deg && r.epoch_offset_s);
    EXPECT_EQ(*r.orbit_phase_deg, RadToDeg(s.orbit.true_anomaly_rad));
    EXPECT_EQ(*r.epoch_offset_s, s.orbit.epoch_offset_s);
    EXPECT_TRUE(*r.orbit_phase_deg >= 0.0 && *r.orbit_phase_deg < 360.0) << *r.orbit_phase_deg;
    EXPECT_TRUE(*r.epoch_offset_s >= 0.0 && *r.epoch_offset_s <= d.epoch_window_s);
    phases.push_back(*r.orbit_phase_deg);
    std::string line = io::FormatCaseRow(r);
    line.pop_back();
    const auto back = io::ParseCaseRow(line);
    ASSERT_TRUE(back.has_value()) << line;
    EXPECT_EQ(back->orbit_phase_deg, r.orbit_phase_deg);
    EXPECT_EQ(back->epoch_offset_s, r.epoch_offset_s);
    EXPECT_EQ(io::FormatCaseRow(*back), io::FormatCaseRow(r));
  }
  EXPECT_NE(phases[0], phases[1]);  // drawn, not the configured 0
  // Without the window the start is the configured one; without an orbit there is none.
  base.orbit.epoch_offset_s = -60.0;
  EXPECT_EQ(
      MakeRecord(MakeCase(base, DispersionParams{}, 9, 0), sim::RunResult{}, 9, 0).epoch_offset_s,
      -60.0);
  const CaseRecord none = MakeRecord(MakeCase(sim::Scenario{}, d, 9, 0), sim::RunResult{}, 9, 0);
  EXPECT_FALSE(none.orbit_phase_deg || none.epoch_offset_s);
  EXPECT_TRUE(io::FormatCaseRow(none).ends_with(",,,none,none\n"));
}

// The summary splits the cases by eclipse at start: counts and acquisition times of each part.
TEST(RunnerTest, TheSummarySplitsTheCasesByEclipseAtStart) {
  std::vector<CaseRecord> records(5);
  for (long k = 0; k < 5; ++k) {
    CaseRecord& c = records[static_cast<std::size_t>(k)];
    c.case_index = k;
    c.eclipse_at_start = k < 2;
    c.success = k != 1;
    if (c.success) c.acquisition_time_s = 100.0 * static_cast<double>(k + 1);
  }
  const CampaignSummary s = Summarize(records);
  EXPECT_EQ(s.eclipse_at_start.success.trials, 2);
  EXPECT_EQ(s.eclipse_at_start.success.successes, 1);
  EXPECT_EQ(s.eclipse_at_start.acquisition_time_s.max, 100.0);
  EXPECT_EQ(s.sunlit_at_start.success.trials, 3);
  EXPECT_EQ(s.sunlit_at_start.success.successes, 3);
  EXPECT_EQ(s.sunlit_at_start.acquisition_time_s.max, 500.0);
}

TEST(RunnerTest, ResumeRefusesACasesCsvOfTheEarlierFormatSayingSo) {
  const std::string old_header =
      "case,seed,success,acquisition_time_s,fuel_kg,pulses,sun_in_view_at_start,initial_alpha_deg,"
      "initial_rate_deg_s,max_alpha_err_deg,max_phi_err_deg,final_pointing_err_deg,final_rate_deg_"
      "s,sim_time_s";
  try {
    io::ReadFinishedCases(old_header + "\n1,9,false,,0,0,true,1,1,1,1,1,1,1\n", "", 9, 100);
    FAIL() << "an old cases.csv was read";
  } catch (const io::CasesCsvError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("cases.csv:1"), std::string::npos) << what;
    EXPECT_NE(what.find("older version"), std::string::npos) << what;
    EXPECT_NE(what.find("inconsistent_readings"), std::string::npos) << what;
  }
}

// Cases 2 and 5 throw (the stand-in for any internal error), case 7 goes non-finite.
CaseRecord Flaky(const sim::Scenario& base, const DispersionParams& d, std::uint64_t seed, long k) {
  if (k == 2 || k == 5) throw std::runtime_error("boom in case " + std::to_string(k));
  if (k == 7) {
    sim::Scenario s = MakeCase(base, d, seed, k);
    s.disturbance_B = Eigen::Vector3d(1e305, 0.0, 0.0);
    return MakeRecord(s, sim::RunSimulation(s), seed, k);
  }
  return RunCase(base, d, seed, k);
}

TEST(RunnerTest, ACaseThatFailsInternallyIsRecordedAsFailedAndTheCampaignGoesOn) {
  std::vector<long> cases(10);
  for (long k = 0; k < 10; ++k) cases[static_cast<std::size_t>(k)] = k;
  for (int threads : {1, 2}) {
    std::vector<CaseRecord> records;
    RunCases(
        sim::Scenario{}, DispersionParams{}, 9, cases, threads,
        [&](const CaseRecord& r) { records.push_back(r); }, {}, Flaky);
    ASSERT_EQ(records.size(), 10u) << threads;
    std::sort(records.begin(), records.end(),
              [](const CaseRecord& a, const CaseRecord& b) { return a.case_index < b.case_index; });
    for (const CaseRecord& r : records) {
      if (r.case_index == 2 || r.case_index == 5) {
        EXPECT_FALSE(r.success);
        EXPECT_EQ(r.failure, "boom in case " + std::to_string(r.case_index));
      } else if (r.case_index == 7) {
        EXPECT_FALSE(r.success);
        EXPECT_NE(r.failure.find("non-finite"), std::string::npos) << r.failure;
        EXPECT_TRUE(std::isfinite(r.final_pointing_err_deg));
        EXPECT_TRUE(std::isfinite(r.final_rate_deg_s));
      } else {
        EXPECT_TRUE(r.success) << r.case_index;
        EXPECT_TRUE(r.failure.empty()) << r.failure;
      }
      // Every record, failed or not, is a well-formed row.
      std::string row = io::FormatCaseRow(r);
      row.pop_back();
      EXPECT_TRUE(io::ParseCaseRow(row).has_value()) << row;
    }
    const CampaignSummary summary = Summarize(records);
    EXPECT_EQ(summary.internal_failures, 3);
    EXPECT_EQ(summary.all.success.successes, 7);
    ASSERT_EQ(summary.first_internal_failures.size(), 3u);
    EXPECT_EQ(summary.first_internal_failures[0].case_index, 2);
    ASSERT_GE(summary.worst.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_FALSE(summary.worst[k].failure.empty());
  }
}

TEST(RunnerTest, AnErrorOfTheCallerStopsTheCampaignAndIsRethrown) {
  std::vector<long> cases(50);
  for (long k = 0; k < 50; ++k) cases[static_cast<std::size_t>(k)] = k;
  long calls = 0;
  EXPECT_THROW(RunCases(sim::Scenario{}, DispersionParams{}, 9, cases, 2,
                        [&](const CaseRecord&) {
                          if (++calls == 3) throw std::runtime_error("disk full");
                        }),
               std::runtime_error);
  EXPECT_EQ(calls, 3);
}

TEST(RunnerTest, ACaseWhoseDispersedThrustersCannotWorkFailsWithTheReason) {
  DispersionParams d;
  d.thruster_misalignment_sigma_rad = DegToRad(20.0);  // some couples no longer serve an axis
  int internal = 0;
  for (long k = 0; k < 20; ++k) {
    const CaseRecord r = RunCase(sim::Scenario{}, d, 1, k);
    if (r.failure.empty()) continue;
    ++internal;
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.failure.find("thrusters"), std::string::npos) << r.failure;
    EXPECT_GT(r.initial_rate_deg_s, 0.0);  // the case's own figures are kept
  }
  EXPECT_GT(internal, 0);
}

TEST(RunnerTest, FailureRowsRoundTripAndResumeReadsThemBack) {
  CaseRecord r;
  r.case_index = 12;
  r.campaign_seed = 3;
  r.failure = "a \"quoted\", comma\nand a line break";
  const std::string row = io::FormatFailureRow(r);
  EXPECT_EQ(row, "12,3,\"a \"\"quoted\"\", comma and a line break\"\n");
  const auto back = io::ParseFailureRow(std::string_view(row).substr(0, row.size() - 1));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->reason, "a \"quoted\", comma and a line break");
  for (const char* bad : {"12,3,unquoted", "12,3,\"a\"b\"", "12,3,\"\"", "x,3,\"a\"", "12,\"a\""}) {
    EXPECT_FALSE(io::ParseFailureRow(bad).has_value()) << bad;
  }

  CaseRecord ok = RunCase(sim::Scenario{}, DispersionParams{}, 3, 11);
  const std::string cases = std::string(io::kCasesHeader) + "\n" + io::FormatCaseRow(ok) +
                            io::FormatCaseRow(r) + "13,3,fal";  // a kill's cut-off
  const std::string failures = std::string(io::kFailuresHeader) + "\n" + row + "14,3,\"x";
  const io::FinishedCases f = io::ReadFinishedCases(cases, failures, 3, 100);
  ASSERT_EQ(f.records.size(), 2u);
  EXPECT_EQ(f.records[1].failure, back->reason);
  EXPECT_TRUE(f.records[0].failure.empty());
  EXPECT_EQ(f.cases_bytes, cases.size() - 8);
  EXPECT_EQ(f.failures_bytes, failures.size() - 7);
  EXPECT_THROW(io::ReadFinishedCases(cases, failures, 4, 100), io::CasesCsvError);  // seed
  EXPECT_THROW(io::ReadFinishedCases("case,seed\n", "", 3, 100), io::CasesCsvError);
  EXPECT_THROW(io::ReadFinishedCases(std::string(io::kCasesHeader) + "\n1,3\n", "", 3, 100),
               io::CasesCsvError);
  // A succeeded case cannot have a failure.
  r.case_index = 11;
  EXPECT_THROW(
      io::ReadFinishedCases(
          cases, std::string(io::kFailuresHeader) + "\n" + io::FormatFailureRow(r), 3, 100),
      io::CasesCsvError);
  EXPECT_TRUE(io::ReadFinishedCases("", "", 3, 100).records.empty());
}

// --resume refuses every inconsistency but the two a kill leaves (a cut last line, and a
// last reason whose row was never written), naming the file and the line.
TEST(RunnerTest, ResumeRefusesRowsAKillCannotLeave) {
  CaseRecord a = RunCase(sim::Scenario{}, DispersionParams{}, 3, 1);
  CaseRecord b = RunCase(sim::Scenario{}, DispersionParams{}, 3, 2);
  CaseRecord failed = b;
  failed.case_index = 5;
  failed.success = false;
  failed.acquisition_time_s.reset();
  failed.failure = "thrusters";
  const std::string header = std::string(io::kCasesHeader) + "\n";
  const std::string fheader = std::string(io::kFailuresHeader) + "\n";
  const auto expect_error = [](const std::string& cases, const std::string& failures,
                               const std::string& mention) {
    try {
      io::ReadFinishedCases(cases, failures, 3, 100);
      ADD_FAILURE() << "accepted; expected: " << mention;
    } catch (const io::CasesCsvError& e) {
      EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
    }
  };
  const std::string ra = io::FormatCaseRow(a), rb = io::FormatCaseRow(b);
  expect_error(header + ra + rb + ra, "",
               "cases.csv:4: case 1 has a second row, a copy of the one at line 2");
  CaseRecord conflicting = a;
  conflicting.fuel_kg += 1.0;
  expect_error(header + ra + io::FormatCaseRow(conflicting), "",
               "cases.csv:3: case 1 has a second row, different from the one at line 2");
  CaseRecord beyond = failed;
  beyond.case_index = 100;
  expect_error(header + ra + io::FormatCaseRow(beyond), "",
               "cases.csv:3: case 100 is beyond this campaign's 100 cases");
  const std::string reason = io::FormatFailureRow(failed);
  CaseRecord other = failed;
  other.case_index = 7;
  expect_error(header + io::FormatCaseRow(failed), fheader + reason + reason,
               "failures.csv:3: case 5 has a second reason");
  expect_error(header + io::FormatCaseRow(failed), fheader + io::FormatFailureRow(other) + reason,
               "failures.csv:2: case 7 has a reason but no row");
  expect_error(header + ra, fheader + io::FormatFailureRow(beyond),
               "failures.csv:2: case 100 is beyond");

  // A kill between a reason and its row: the reason is cut, every row kept.
  const std::string cases = header + ra + io::FormatCaseRow(failed);
  const std::string failures = fheader + reason + io::FormatFailureRow(other);
  const io::FinishedCases f = io::ReadFinishedCases(cases, failures, 3, 100);
  ASSERT_EQ(f.records.size(), 2u);
  EXPECT_EQ(f.records[1].failure, "thrusters");
  EXPECT_EQ(f.cases_bytes, cases.size());
  EXPECT_EQ(f.failures_bytes, fheader.size() + reason.size());
}

TEST(RunnerTest, SummaryIsIndependentOfOrderAndPutsFailuresFirst) {
  std::vector<CaseRecord> records;
  for (long k = 0; k < 6; ++k) {
    CaseRecord c;
    c.case_index = k;
    c.success = k != 3;
    if (c.success) c.acquisition_time_s = 100.0 + static_cast<double>(k);
    c.final_pointing_err_deg = k == 3 ? 40.0 : 0.1;
    c.sun_in_view_at_start = k % 2 == 0;
    records.push_back(c);
  }
  const CampaignSummary a = Summarize(records);
  std::reverse(records.begin(), records.end());
  const CampaignSummary b = Summarize(records);
  EXPECT_EQ(a.all.success.successes, 5);
  EXPECT_EQ(a.sun_in_view.success.trials, 3);
  ASSERT_EQ(a.worst.size(), 5u);
  EXPECT_EQ(a.worst[0].case_index, 3);
  EXPECT_EQ(a.worst[1].case_index, 5);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(a.worst[k].case_index, b.worst[k].case_index);
  EXPECT_EQ(a.all.acquisition_time_s.median, b.all.acquisition_time_s.median);
}

}  // namespace
}  // namespace heliotrope::campaign

namespace heliotrope::campaign {
namespace {

// A case's faults reach its row as labels and read back; the summary splits by their class.
TEST(RunnerFaultTest, TheFaultColumnNamesTheCasesFaultsAndTheSummarySplitsByThem) {
  sim::Scenario base;
  base.time_limit_s = 5.0;
  DispersionParams d;
  d.fault_probability = 1.0;
  d.fault_kinds = {"cell:dead"};
  d.fault_start_max_s = 2.0;
  std::vector<CaseRecord> records;
  for (long k = 0; k < 3; ++k) records.push_back(RunCase(base, d, 4, k));
  records.push_back(RunCase(base, DispersionParams{}, 4, 3));
  for (const CaseRecord& r : records) {
    std::string line = io::FormatCaseRow(r);
    line.pop_back();
    const auto back = io::ParseCaseRow(line);
    ASSERT_TRUE(back) << line;
    EXPECT_EQ(back->fault, r.fault);
  }
  EXPECT_EQ(records[0].fault.rfind("cell", 0), 0u) << records[0].fault;
  EXPECT_NE(records[0].fault.find(":dead@"), std::string::npos) << records[0].fault;
  EXPECT_EQ(records[3].fault, "none");
  EXPECT_EQ(FaultClassOf(records[0]), "cell:dead");
  const CampaignSummary s = Summarize(records);
  ASSERT_EQ(s.by_fault.size(), 2u);
  EXPECT_EQ(s.by_fault[0].first, "none");
  EXPECT_EQ(s.by_fault[0].second.success.trials, 1);
  EXPECT_EQ(s.by_fault[1].first, "cell:dead");
  EXPECT_EQ(s.by_fault[1].second.success.trials, 3);
  // Two faults: their classes joined in order.
  CaseRecord two = records[0];
  two.fault = "thruster3:stuck_on@10;cell1:dead@4.5";
  EXPECT_EQ(FaultClassOf(two), "thruster:stuck_on+cell:dead");
  // A label that is not one is refused in a row.
  for (const char* bad : {"cell2:dead", "cell2:dead@1,x", "", "None"}) {
    CaseRecord r = records[3];
    r.fault = bad;
    std::string line = io::FormatCaseRow(r);
    line.pop_back();
    EXPECT_FALSE(io::ParseCaseRow(line)) << line;
  }
}

}  // namespace
}  // namespace heliotrope::campaign

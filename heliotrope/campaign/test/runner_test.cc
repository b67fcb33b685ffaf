#include "heliotrope/campaign/runner.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "heliotrope/campaign/summary.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/io/cases_csv.h"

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

TEST(RunnerTest, ACaseThatCannotRunIsNamed) {
  sim::Scenario base;
  base.step_s = 0.0;
  try {
    RunCases(base, DispersionParams{}, 9, {4}, 1, [](const CaseRecord&) {});
    FAIL() << "a step of 0 ran";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.field(), "case 4: step_s");
    EXPECT_EQ(error.value(), "0");
  }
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
  EXPECT_FALSE(
      io::ParseCaseRow("1,9,true,,0,0,true,1,1,1,1,1,1,1").has_value());  // success needs a time
  EXPECT_FALSE(io::ParseCaseRow("1,9,maybe,3,0,0,true,1,1,1,1,1,1,1").has_value());
  EXPECT_FALSE(io::ParseCaseRow("-1,9,false,,0,0,true,1,1,1,1,1,1,1").has_value());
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

#include "heliotrope/io/table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "heliotrope/io/cases_csv.h"
#include "heliotrope/io/trace_csv.h"

namespace heliotrope::io {
namespace {

TEST(TableTest, TheColumnsAreTheHeadersNames) {
  EXPECT_EQ(CsvHeader(CaseColumns()), kCasesHeader);
  EXPECT_EQ(CsvHeader(TraceColumns()), kTraceHeader);
}

// Every column gives the kind it says (the Python module's arrays rely on it): a kReal
// column a number or nothing, the others their kind, for rows with and without the
// optional values.
template <typename Row>
void ExpectKinds(std::span<const Column<Row>> columns, const Row& row) {
  for (const Column<Row>& column : columns) {
    const Cell cell = column.value(row);
    switch (column.kind) {
      case CellKind::kInteger:
        EXPECT_TRUE(std::holds_alternative<long>(cell)) << column.name;
        break;
      case CellKind::kSeed:
        EXPECT_TRUE(std::holds_alternative<std::uint64_t>(cell)) << column.name;
        break;
      case CellKind::kFlag:
        EXPECT_TRUE(std::holds_alternative<bool>(cell)) << column.name;
        break;
      case CellKind::kReal:
        EXPECT_TRUE(std::holds_alternative<double>(cell) ||
                    std::holds_alternative<std::monostate>(cell))
            << column.name;
        break;
      case CellKind::kText:
        EXPECT_TRUE(std::holds_alternative<std::string>(cell)) << column.name;
        break;
    }
  }
}

TEST(TableTest, EveryColumnGivesItsKind) {
  campaign::CaseRecord with;
  with.acquisition_time_s = 12.5;
  with.orbit_phase_deg = 10.0;
  with.epoch_offset_s = 3.0;
  ExpectKinds(CaseColumns(), with);
  ExpectKinds(CaseColumns(), campaign::CaseRecord{});
  sim::TraceRow row{};
  row.q_NB = Eigen::Quaterniond::Identity();
  ExpectKinds(TraceColumns(), row);
  row.estimate_valid = true;
  row.fdir_flags = 1;
  ExpectKinds(TraceColumns(), row);
}

// Rows that the writer before the column tables wrote (a lunar campaign's cases.csv) and
// a failed case: each read back and written again is the same text.
TEST(TableTest, CaseRowsAreWrittenAsBefore) {
  for (const std::string line :
       {"1,1,true,91.3,0.021418841421267588,440,true,48.274900756299544,1.0610761563006021,"
        "0.6323595792042145,6.008387548519571,0.4385915843993417,0.004901049694911936,191.3,0,"
        "false,0,230.07478971686228,2115047.695172606,none,none",
        "0,1,true,68.2,0.03553619573190381,756,false,24.271993722966144,0.9530178388847477,"
        "63.70995728208472,26.152848569153914,0.5769254812170533,0.013560872617078834,2101.3,"
        "42,true,1943.7,282.7055180959259,1142639.0555325598,none,none",
        "9,2,false,,0.5,3,false,120,0.25,0,0,179.5,0.5,3600,0,false,0,,,cell2:stuck@35.2,"
        "cell2@35.3"}) {
    const auto record = ParseCaseRow(line);
    ASSERT_TRUE(record) << line;
    EXPECT_EQ(FormatCaseRow(*record), line + "\n");
  }
}

// A trace row as the writer before the column tables wrote it: the estimate's two empty
// fields, integers without a point, the FDIR's state in words.
TEST(TableTest, TraceRowsAreWrittenAsBefore) {
  sim::TraceRow row{};
  row.t_s = 0.1;
  row.sun_B = Eigen::Vector3d(1, 0, 0);
  row.w_B = Eigen::Vector3d::Zero();
  row.q_NB = Eigen::Quaterniond(0.5, -0.5, 0.5, 0.5);
  row.mode = control::Mode::kTurn;
  row.lit = 2;
  row.fuel_kg = 0.5;
  row.sun_fraction = 1.0;
  row.albedo = {0.0, 0.0, 0.0, 0.25};
  std::string out;
  AppendTraceRow(row, &out);
  EXPECT_EQ(out,
            "0.1,0,0,,,1,0,0,0,0,0,0.5,-0.5,0.5,0.5,turn,2,0.5,1,ok,0,0,0,0.25,0,0,0,0,none,,,,,,,"
            ",\n");
  // The cells' currents, the firing thrusters (numbered from 1) and the bodies in view.
  row.currents = {0.5, 0.0, 0.25, 1.0};
  row.thrusters_on = (1U << 0) | (1U << 8) | (1U << 11);
  row.moon_B = Eigen::Vector3d(0, 0, -1);
  row.moon_radius_rad = DegToRad(30.0);
  out.clear();
  AppendTraceRow(row, &out);
  const std::string moon = ",0.25,0.5,0,0.25,1,1+9+12,0,0,-1,";
  const std::size_t at = out.find(moon);
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_NEAR(std::stod(out.substr(at + moon.size())), 30.0, 1e-12) << out;
  EXPECT_TRUE(out.ends_with(",,,,\n")) << out;
  row.thrusters_on = 0;
  row.currents = {};
  row.moon_B = Eigen::Vector3d::Zero();
  row.estimate_valid = true;
  row.fdir_flags = 1;
  out.clear();
  AppendTraceRow(row, &out);
  EXPECT_TRUE(out.starts_with("0.1,0,0,0,0,1,")) << out;
  EXPECT_EQ(out.find(",ok,"), std::string::npos) << out;
}

TEST(TableTest, CellsAreWrittenAsCsvHasThem) {
  const auto written = [](const Cell& cell) {
    std::string out;
    AppendCell(cell, &out);
    return out;
  };
  EXPECT_EQ(written(Cell()), "");
  EXPECT_EQ(written(Cell(-12L)), "-12");
  EXPECT_EQ(written(Cell(std::numeric_limits<std::uint64_t>::max())), "18446744073709551615");
  EXPECT_EQ(written(Cell(true)), "true");
  EXPECT_EQ(written(Cell(false)), "false");
  EXPECT_EQ(written(Cell(0.1)), "0.1");  // shortest round trip
  EXPECT_EQ(std::stod(written(Cell(M_PI))), M_PI);
  EXPECT_EQ(written(Cell(std::string("cell2:stuck@35.2"))), "cell2:stuck@35.2");
}

TEST(TableTest, ARowIsItsCellsCommaSeparated) {
  struct Pair {
    long a;
    double b;
  };
  const Column<Pair> columns[] = {
      {"a", CellKind::kInteger, [](const Pair& p) { return Cell(p.a); }},
      {"b", CellKind::kReal, [](const Pair& p) { return Cell(p.b); }}};
  std::string out = "x\n";
  AppendCsvRow<Pair>(columns, {3, 2.5}, &out);
  EXPECT_EQ(out, "x\n3,2.5\n");
  EXPECT_EQ(CsvHeader<Pair>(columns), "a,b");
}

}  // namespace
}  // namespace heliotrope::io

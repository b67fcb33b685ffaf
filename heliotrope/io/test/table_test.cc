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
  const Column<Pair> columns[] = {{"a", CellKind::kInteger, [](const Pair& p) { return Cell(p.a); }},
                                  {"b", CellKind::kReal, [](const Pair& p) { return Cell(p.b); }}};
  std::string out = "x\n";
  AppendCsvRow<Pair>(columns, {3, 2.5}, &out);
  EXPECT_EQ(out, "x\n3,2.5\n");
  EXPECT_EQ(CsvHeader<Pair>(columns), "a,b");
}

}  // namespace
}  // namespace heliotrope::io

#pragma once
/// The columns of a table of rows (cases.csv, trace.csv), described once: each column's
/// name, the kind of its values and how a row gives its value. The CSV writers and the
/// Python module's arrays are made from the same description.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>

namespace heliotrope::io {

/// One cell: nothing (an empty CSV field), an integer, a seed, a flag, a number or text.
using Cell = std::variant<std::monostate, long, std::uint64_t, bool, double, std::string>;

/// What a column holds; a kReal column may also hold nothing (a number that does not exist,
/// as acquisition_time_s of a failed case), the others always hold their kind.
enum class CellKind { kInteger, kSeed, kFlag, kReal, kText };

template <typename Row>
struct Column {
  std::string_view name;
  CellKind kind;
  Cell (*value)(const Row&);
};

/// The cell as CSV writes it: nothing as an empty field, numbers in shortest round-trip
/// form, flags as true/false, text as it is (the tables' texts hold no comma or quote).
void AppendCell(const Cell& cell, std::string* out);

/// One row of `columns`, comma-separated, and a newline.
template <typename Row>
void AppendCsvRow(std::span<const Column<Row>> columns, const Row& row, std::string* out) {
  bool first = true;
  for (const Column<Row>& column : columns) {
    if (!first) out->push_back(',');
    first = false;
    AppendCell(column.value(row), out);
  }
  out->push_back('\n');
}

/// The names of `columns`, comma-separated (a CSV header without its newline).
template <typename Row>
std::string CsvHeader(std::span<const Column<Row>> columns) {
  std::string out;
  for (const Column<Row>& column : columns) {
    if (!out.empty()) out.push_back(',');
    out += column.name;
  }
  return out;
}

}  // namespace heliotrope::io

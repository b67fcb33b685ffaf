#pragma once
// The grid of `heliotrope sweep` (docs/envelope.md): each --key KEY=START:STOP:STEP (a range)
// or KEY=v1,v2,... (a list) is one axis; several axes give their Cartesian product, the first
// axis outermost. Every value is TOML text that `--set KEY=<value>` reads back as the same
// value: a range's i-th value is START + i·STEP, written in the shortest form that reads back
// as the same double.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace heliotrope::cli {

/// The most values one --key may give, and the most points of a whole grid.
inline constexpr long kMaxAxisPoints = 1000;
inline constexpr long kMaxSweepPoints = 10000;

/// A --key that cannot be swept: what() is one line naming the argument, the value and what
/// is allowed.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SweepAxis {
  std::string key;                  ///< the configuration key, as given ("thrusters.thrust_n")
  std::string spec;                 ///< what followed '=', as given
  std::vector<std::string> values;  ///< the values, as TOML text for --set, in order
  /// The key holds a list of strings (dispersion.fault_kinds): each value is one item, and
  /// the point sets the one-item list of it (["cell:dead"]).
  bool one_item_lists = false;
};

/// One --key argument, "KEY=START:STOP:STEP" or "KEY=v1,v2,...". A range needs a key that
/// holds one number or integer; a list, any key of one number, integer, true/false or string,
/// or a key of a list of strings, whose values are then one item each (and may hold ':').
/// An unknown key is refused with the configuration reader's own message. Throws SweepError.
SweepAxis ParseSweepKey(std::string_view argument);

/// Every --key, in order; a key given twice, or a grid of more than kMaxSweepPoints points,
/// is refused. Throws SweepError.
std::vector<SweepAxis> ParseSweepGrid(const std::vector<std::string>& arguments);

/// The grid's points in order (the last axis varying fastest): for each, one value per axis.
std::vector<std::vector<std::string>> SweepPoints(const std::vector<SweepAxis>& axes);

/// The point's settings, "KEY=VALUE" for each axis, as --set takes them (KEY=["VALUE"] for
/// a key of a list of strings).
std::vector<std::string> PointSets(const std::vector<SweepAxis>& axes,
                                   const std::vector<std::string>& values);

/// The point's folder under DIR/points: its number, zero-padded, then each key's last part
/// and value, any character but [A-Za-z0-9._+=-] as '_', cut to a safe length
/// ("0003_rate_max_deg_s=2.5").
std::string PointFolder(std::size_t index, const std::vector<SweepAxis>& axes,
                        const std::vector<std::string>& values);

/// What the grid is, as DIR/sweep.txt holds it (beside the campaign's fingerprint): a sweep
/// resumes only into a folder whose definition matches.
std::string SweepDefinition(const std::vector<SweepAxis>& axes);

}  // namespace heliotrope::cli

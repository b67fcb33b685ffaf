#pragma once
/// The configuration reader's merged document (internal to heliotrope_io): the default
/// document overlaid by a file and --set values, every key checked against the default's type
/// and remembered with where its value came from.

#include <Eigen/Core>
#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "heliotrope/io/config.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/toml_screen.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::io {

/// The default document, parsed once.
const toml::table& DefaultTable();
/// The key's default, as the schema: an empty array replaced by its element schema.
const toml::node& Schema(const std::string& path, const toml::node& expected);
/// "FILE:LINE" of the node, or `fallback`.
std::string Where(const toml::node& node, std::string_view fallback);
/// "an integer", "an array of numbers", ...; `items` gives the plural for array elements;
/// `deep` = false leaves an array's items unnamed (a given array may mix types).
std::string Describe(const toml::node& node, bool items = false, bool deep = true);
/// The value as `heliotrope config` prints it.
std::string Show(const toml::node& node);
/// A value as error messages echo it: cut by Shorten.
std::string Echo(const toml::node& node);
/// True when `given` may stand where `expected` (the default) stands.
bool Compatible(const toml::node& expected, const toml::node& given);
/// Stores `given` under the schema's type: integers become floats where floats are due.
void Store(toml::table& parent, std::string_view key, const toml::node& expected,
           const toml::node& given);
/// Every leaf key of `table`, in document order.
std::vector<std::string> LeafKeys(const toml::table& table, const std::string& prefix = "");
/// The names directly in `table`.
std::vector<std::string> Names(const toml::table& table);
/// What may stand where the unknown key `path` stands: its table's keys, or the tables.
std::string KnownNear(const std::string& path);

// Throws, for the first problem of `text`, "WHERE: KEY: WHAT" (WHERE = `where(line)`, KEY
// `key` if given, else the problem's key if any).
template <typename Where>
void CheckText(std::string_view text, Where where, const std::string& key = "") {
  if (const auto problem = ScreenToml(text)) {
    const std::string& named = key.empty() || problem->key.empty() ? problem->key : key;
    throw ConfigError(fmt::format("{}: {}{}", where(problem->line),
                                  named.empty() ? "" : named + ": ", problem->what));
  }
}


class Builder {
 public:
  Builder() : merged_(DefaultTable()) {
    for (const std::string& key : LeafKeys(merged_)) origin_[key] = where_[key] = "default";
  }

  // Applies the leaves of `overlay` below `prefix`; `fallback` names the source when a node
  // carries no line (a --set value).
  void Apply(const toml::table& overlay, const std::string& fallback,
             const std::string& prefix = "") {
    for (const auto& [key, node] : overlay) {
      const std::string path =
          prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      if (const auto* sub = node.as_table(); sub && IsSection(path)) {
        Apply(*sub, fallback, path);
        continue;
      }
      const std::string where = Where(node, fallback);
      Set(path, node, where, where);
    }
  }

  // Sets `path` from `origin` ("FILE:LINE", "--set 'key=value'"), which messages show as
  // `where` (a --set argument cut by Shorten).
  void Set(const std::string& path, const toml::node& node, const std::string& origin,
           const std::string& where) {
    const toml::node* expected = DefaultTable().at_path(path).node();
    if (expected != nullptr && expected->is_table() && !path.empty()) {
      throw ConfigError(fmt::format(
          "{}: '{}' (= {}) is a table, not a key: set one of its keys, {}.{}", where, path,
          Echo(node), path, fmt::join(Names(*expected->as_table()), ", " + path + ".")));
    }
    if (expected == nullptr || origin_.count(path) == 0) {
      if (node.is_table()) {
        throw ConfigError(fmt::format("{}: unknown key '{}' (a table); {}", where, Shorten(path),
                                      KnownNear(path)));
      }
      throw ConfigError(fmt::format("{}: unknown key '{}' (= {}); {}", where, Shorten(path),
                                    Echo(node), KnownNear(path)));
    }
    const toml::node& schema = Schema(path, *expected);
    if (!Compatible(schema, node)) {
      throw ConfigError(fmt::format("{}: key '{}' must be {}, got {} ({})", where, path,
                                    Describe(schema), Describe(node, false, false), Echo(node)));
    }
    const std::size_t dot = path.rfind('.');
    toml::table* parent =
        dot == std::string::npos ? &merged_ : merged_.at_path(path.substr(0, dot)).as_table();
    Store(*parent, dot == std::string::npos ? path : path.substr(dot + 1), schema, node);
    origin_[path] = origin;
    where_[path] = where;
  }

  bool Has(const std::string& path) const { return origin_.count(path) > 0; }
  // Where the key's value came from, as messages show it; "configuration" for a name that is
  // not a key.
  std::string Origin(const std::string& path) const {
    const auto it = where_.find(path);
    return it == where_.end() ? std::string("configuration") : it->second;
  }
  // The key's value as `heliotrope config` prints it, and as error messages echo it.
  std::string Shown(const std::string& path) const { return Show(*merged_.at_path(path).node()); }
  std::string Echoed(const std::string& path) const { return Echo(*merged_.at_path(path).node()); }

  // Throws "ORIGIN: key = VALUE is not allowed: ALLOWED".
  // A float, or an integer as the nearest double: toml++'s value<double>() refuses an
  // integer that a double cannot hold exactly (4444444444444444220, found by fuzzing).
  double AsNumber(const toml::node& node, const std::string& path) const {
    if (const auto* f = node.as_floating_point()) return f->get();
    if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
    Fail(path, "a number");
  }

  [[noreturn]] void Fail(const std::string& path, const std::string& allowed) const {
    throw ConfigError(
        fmt::format("{}: {} = {} is not allowed: {}", Origin(path), path, Echoed(path), allowed));
  }

  double Number(const std::string& path) const {
    return AsNumber(*merged_.at_path(path).node(), path);
  }
  // A number in [lo, hi] (ends excluded where open); `allowed` is the message.
  double NumberIn(const std::string& path, double lo, double hi, bool lo_open, bool hi_open,
                  const std::string& allowed) const {
    const double v = Number(path);
    const bool ok =
        std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) Fail(path, allowed);
    return v;
  }
  std::string String(const std::string& path) const {
    return merged_.at_path(path).value<std::string>().value();
  }
  std::vector<std::string> Strings(const std::string& path) const {
    std::vector<std::string> out;
    for (const toml::node& item : *merged_.at_path(path).as_array()) {
      out.push_back(item.as_string()->get());  // the schema admits strings alone
    }
    return out;
  }
  bool Bool(const std::string& path) const { return merged_.at_path(path).value<bool>().value(); }
  std::int64_t Integer(const std::string& path) const {
    return merged_.at_path(path).value<std::int64_t>().value();
  }
  std::int64_t IntegerIn(const std::string& path, std::int64_t lo, std::int64_t hi,
                         const std::string& allowed) const {
    const std::int64_t v = Integer(path);
    if (v < lo || v > hi) Fail(path, allowed);
    return v;
  }
  // An array of numbers; `count` > 0 demands exactly that many.
  std::vector<double> Numbers(const std::string& path, std::size_t count = 0) const {
    std::vector<double> out;
    for (const toml::node& item : *merged_.at_path(path).as_array())
      out.push_back(AsNumber(item, path));
    if (count > 0 && out.size() != count) {
      Fail(path, fmt::format("an array of {} numbers", count));
    }
    return out;
  }
  Eigen::Vector3d Vector3(const std::string& path) const {
    const auto v = Numbers(path, 3);
    return {v[0], v[1], v[2]};
  }
  // A direction: only its sense matters, so a finite non-zero vector is scaled to a largest
  // component of 1 (1e300 or 1e-300 components then normalise without overflow).
  Eigen::Vector3d Direction(const std::string& path) const {
    const Eigen::Vector3d v = Vector3(path);
    const double largest = v.cwiseAbs().maxCoeff();
    return v.allFinite() && largest > 0.0 ? Eigen::Vector3d(v / largest) : v;
  }
  Eigen::Matrix3d Matrix3(const std::string& path) const {
    const auto v = Numbers(path, 9);
    Eigen::Matrix3d m;
    m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    return m;
  }
  // An array of arrays of `count` numbers each.
  std::vector<std::vector<double>> Rows(const std::string& path, std::size_t count) const {
    std::vector<std::vector<double>> rows;
    for (const toml::node& row : *merged_.at_path(path).as_array()) {
      const toml::array* items = row.as_array();
      if (items == nullptr || items->size() != count) {
        Fail(path, fmt::format("[] or a list of arrays of {} numbers each", count));
      }
      std::vector<double> values;
      for (const toml::node& item : *items) values.push_back(AsNumber(item, path));
      rows.push_back(values);
    }
    return rows;
  }

  // The merged value of `path`, a key.
  const toml::node& Node(const std::string& path) const { return *merged_.at_path(path).node(); }

  std::vector<ResolvedKey> Resolved() const {
    std::vector<ResolvedKey> resolved;
    for (const std::string& key : LeafKeys(DefaultTable())) {
      resolved.push_back({key, Shown(key), origin_.at(key)});
    }
    return resolved;
  }

 private:
  bool IsSection(const std::string& path) const {
    const toml::node* node = DefaultTable().at_path(path).node();
    return node != nullptr && node->is_table();
  }

  toml::table merged_;
  std::map<std::string, std::string> origin_;  // every key's origin, whole
  std::map<std::string, std::string> where_;   // ... as messages show it
};

/// The key `faults` (an array of inline tables) into `scenario->faults`, each field checked,
/// errors naming the fault by its place: "faults[2].index = 13 is not allowed: ...". Needs
/// the scenario's thrusters (a thruster's index) read first.
void ReadFaults(const Builder& builder, sim::Scenario* scenario);

/// Applies the --set argument `setting` ("key=value": the value as TOML, or as a string when
/// it is a bare word).
void ApplySet(Builder& builder, const std::string& setting);

}  // namespace heliotrope::io

// The key `faults`: an array of inline tables, one per injected fault (docs/faults.md).

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/fault/fault.h"
#include "heliotrope/io/config_builder.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::io {
namespace {

constexpr std::array<std::string_view, 6> kFields{"component", "index",      "kind",
                                                  "start_s",   "duration_s", "value"};

// One fault's table, read field by field; every message names "faults[N].FIELD".
class FaultReader {
 public:
  FaultReader(const Builder& b, const toml::table& table, std::size_t number)
      : table_(table),
        where_(Where(table, b.Origin("faults"))),
        echo_(b.Echoed("faults")),
        name_(fmt::format("faults[{}]", number)) {}

  fault::Fault Read(int n_thrusters) const {
    for (const auto& [key, node] : table_) {
      if (std::find(kFields.begin(), kFields.end(), key.str()) == kFields.end()) {
        Fail(std::string(key.str()), Echo(node),
             fmt::format("a field of a fault: {}", fmt::join(kFields, ", ")));
      }
    }
    fault::Fault f;
    const std::string component = Text("component");
    const auto c = fault::ParseComponent(component);
    if (!c) Fail("component", Quoted(component), "\"cell\", \"thruster\" or \"gyro\"");
    f.component = *c;
    f.index = static_cast<int>(Integer("index"));
    const std::string kind = Text("kind");
    const auto k = fault::ParseKind(f.component, kind);
    if (!k) Fail("kind", Quoted(kind), Kinds(f.component));
    f.kind = *k;
    f.start_s = Number("start_s", true);
    if (table_.contains("duration_s")) f.duration_s = Number("duration_s", true);
    const bool takes_value = fault::TakesValue(f.component, f.kind);
    if (table_.contains("value") && !takes_value) {
      Fail("value", Echo(*table_.get("value")),
           fmt::format("no value for a {} {} fault (leave it out)", component, kind));
    }
    if (takes_value) f.value = Number("value", true);
    if (f.component == fault::Component::kGyro) f.value = DegToRad(f.value);  // deg/s → rad/s
    try {
      fault::ValidateFault(f, n_thrusters, sim::kMaxTimeS);
    } catch (const ParameterError& error) {
      const std::string field = error.field();
      Fail(field, Echo(*table_.get(field)), InFileUnits(f, field, error.allowed()));
    }
    return f;
  }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& value,
                         const std::string& allowed) const {
    throw ConfigError(fmt::format("{}: faults = {} is not allowed: {}.{} = {}: {}", where_, echo_,
                                  name_, field, value, allowed));
  }
  const toml::node& Field(const std::string& field) const {
    const toml::node* node = table_.get(field);
    if (node == nullptr) Fail(field, "(missing)", "every fault needs component, index, kind and "
                                                 "start_s (duration_s and value as its kind needs)");
    return *node;
  }
  std::string Text(const std::string& field) const {
    const toml::node& node = Field(field);
    if (!node.is_string()) Fail(field, Echo(node), "a string");
    return node.as_string()->get();
  }
  std::int64_t Integer(const std::string& field) const {
    const toml::node& node = Field(field);
    if (!node.is_integer()) Fail(field, Echo(node), "an integer");
    return node.as_integer()->get();
  }
  double Number(const std::string& field, bool finite) const {
    const toml::node& node = Field(field);
    double v = 0.0;
    if (const auto* f = node.as_floating_point()) {
      v = f->get();
    } else if (const auto* i = node.as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      Fail(field, Echo(node), "a number");
    }
    if (finite && !std::isfinite(v)) Fail(field, Echo(node), "a finite number");
    return v;
  }
  static std::string Quoted(const std::string& text) {
    return Echo(toml::value<std::string>(text));
  }
  static std::string Kinds(fault::Component c) {
    std::string out;
    for (fault::Kind k : fault::KindsOf(c)) {
      out += fmt::format("{}\"{}\"", out.empty() ? "" : ", ", fault::KindName(k));
    }
    return fmt::format("for a {}: {}", fault::ComponentName(c), out);
  }
  // The gyro's value ranges in the file's deg/s.
  static std::string InFileUnits(const fault::Fault& f, const std::string& field,
                                 const std::string& allowed) {
    if (f.component != fault::Component::kGyro || field != "value") return allowed;
    return f.kind == fault::Kind::kBiasStep
               ? "for a gyro bias_step fault, -360 <= value <= 360 (deg/s)"
               : "for a gyro noisy fault, 0 <= value <= 360 (deg/s)";
  }

  const toml::table& table_;
  std::string where_;
  std::string echo_;  // the whole key's value, as messages echo it
  std::string name_;
};

}  // namespace

void ReadFaults(const Builder& b, sim::Scenario* s) {
  s->faults.clear();
  const toml::array& items = *b.Node("faults").as_array();
  const int n_thrusters = static_cast<int>(s->thrusters.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const toml::table* table = items.get(i)->as_table();
    if (table == nullptr) {
      throw ConfigError(fmt::format("{}: faults = {} is not allowed: faults[{}] = {}: an inline "
                                    "table {{component = ..., index = ..., kind = ..., start_s = "
                                    "...}}",
                                    b.Origin("faults"), b.Echoed("faults"), i + 1,
                                    Echo(*items.get(i))));
    }
    s->faults.push_back(FaultReader(b, *table, i + 1).Read(n_thrusters));
  }
}

}  // namespace heliotrope::io

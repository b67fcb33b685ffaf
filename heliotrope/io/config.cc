#include "heliotrope/io/config.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <fstream>
#include <map>
#include <sstream>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::io {
namespace {

// Keep every key documented with its unit: this text is what `heliotrope config` prints.
constexpr std::string_view kDefaultToml =
    R"(# heliotrope configuration. Print it with `heliotrope config`, edit a copy, pass it with
# --config FILE, and override single keys with --set key=value.

[sensor]
# The four-cell pyramid sun sensor (SPEC section 2; the paper's eqs. 1-6).
# [deg] tilt of each face to the base plane, 0 < beta_deg < 90.
# Default arctan(sqrt 6), which puts the paper's alpha_gr at 60 deg.
beta_deg = 67.79234570140352
# [deg] largest off-boresight angle at which no cell is shaded by the baffle, 0 < alpha_m_deg < 90
alpha_m_deg = 70.0
# [deg] incidence angle from which a cell gives no current (total reflection), 0 < eps_pr_deg <= 90
eps_pr_deg = 85.0
# [current unit, e.g. mA] current of a fully lit cell at normal incidence, > 0
i_max = 1.0

[estimator]
# Sun-direction recovery: "paper" (SPEC section 3, the paper's method).
name = "paper"
)";

std::string Where(const toml::node& node, std::string_view fallback) {
  const toml::source_region& src = node.source();
  if (src.path && src.begin.line > 0) return fmt::format("{}:{}", *src.path, src.begin.line);
  return std::string(fallback);
}

std::string Describe(const toml::node& node) {
  if (node.is_floating_point() || node.is_integer()) return "a number";
  if (node.is_boolean()) return "true or false";
  if (node.is_string()) return "a string";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "a date or time";
}

std::string Show(const toml::node& node) {
  std::ostringstream out;
  if (node.is_table()) {
    out << "{...}";
  } else {
    node.visit([&](const auto& value) { out << value; });
  }
  return out.str();
}

bool Compatible(const toml::node& expected, const toml::node& given) {
  if (expected.is_floating_point()) return given.is_floating_point() || given.is_integer();
  if (const auto* array = expected.as_array()) {
    const auto* given_array = given.as_array();
    if (!given_array) return false;
    if (array->empty()) return true;
    for (const toml::node& item : *given_array) {
      if (!Compatible(*array->get(0), item)) return false;
    }
    return true;
  }
  return expected.type() == given.type();
}

// The value stored under the default's type: integers become floats where floats are due.
void Store(toml::table& parent, std::string_view key, const toml::node& expected,
           const toml::node& given) {
  if (expected.is_floating_point() && given.is_integer()) {
    parent.insert_or_assign(key, static_cast<double>(given.as_integer()->get()));
  } else if (const auto* array = expected.as_array();
             array && !array->empty() && array->get(0)->is_floating_point()) {
    toml::array converted;
    for (const toml::node& item : *given.as_array()) {
      converted.push_back(item.is_integer() ? static_cast<double>(item.as_integer()->get())
                                            : item.as_floating_point()->get());
    }
    parent.insert_or_assign(key, std::move(converted));
  } else {
    given.visit([&](const auto& value) { parent.insert_or_assign(key, value); });
  }
}

std::vector<std::string> LeafKeys(const toml::table& table, const std::string& prefix = "") {
  std::vector<std::string> keys;
  for (const auto& [key, node] : table) {
    const std::string path =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const auto* sub = node.as_table()) {
      auto more = LeafKeys(*sub, path);
      keys.insert(keys.end(), more.begin(), more.end());
    } else {
      keys.push_back(path);
    }
  }
  return keys;
}

class Builder {
 public:
  Builder() : merged_(toml::parse(kDefaultToml, std::string_view("default"))) {
    for (const std::string& key : LeafKeys(merged_)) origin_[key] = "default";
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
      Set(path, node, Where(node, fallback));
    }
  }

  void Set(const std::string& path, const toml::node& node, const std::string& where) {
    const toml::node* expected = merged_.at_path(path).node();
    if (expected == nullptr || origin_.count(path) == 0) {
      throw ConfigError(fmt::format("{}: unknown key '{}'; known keys: {}", where, path,
                                    fmt::join(LeafKeys(DefaultTable()), ", ")));
    }
    if (!Compatible(*expected, node)) {
      throw ConfigError(fmt::format("{}: key '{}' must be {}, got {} ({})", where, path,
                                    Describe(*expected), Describe(node), Show(node)));
    }
    const std::size_t dot = path.rfind('.');
    toml::table* parent =
        dot == std::string::npos ? &merged_ : merged_.at_path(path.substr(0, dot)).as_table();
    Store(*parent, dot == std::string::npos ? path : path.substr(dot + 1), *expected, node);
    origin_[path] = where;
  }

  double Number(const std::string& path) const {
    return merged_.at_path(path).value<double>().value();
  }
  std::string String(const std::string& path) const {
    return merged_.at_path(path).value<std::string>().value();
  }
  const std::string& Origin(const std::string& path) const { return origin_.at(path); }

  std::vector<ResolvedKey> Resolved() const {
    std::vector<ResolvedKey> resolved;
    for (const std::string& key : LeafKeys(DefaultTable())) {
      resolved.push_back({key, Show(*merged_.at_path(key).node()), origin_.at(key)});
    }
    return resolved;
  }

 private:
  static const toml::table& DefaultTable() {
    static const toml::table table = toml::parse(kDefaultToml, std::string_view("default"));
    return table;
  }
  bool IsSection(const std::string& path) const {
    const toml::node* node = DefaultTable().at_path(path).node();
    return node != nullptr && node->is_table();
  }

  toml::table merged_;
  std::map<std::string, std::string> origin_;
};

// "key=value" → the value as TOML, or as a string when it is not valid TOML.
void ApplySet(Builder& builder, const std::string& setting) {
  const std::size_t eq = setting.find('=');
  const std::string where = fmt::format("--set '{}'", setting);
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(fmt::format("{}: expected key=value, e.g. --set sensor.beta_deg=60", where));
  }
  std::string key = setting.substr(0, eq);
  std::string value = setting.substr(eq + 1);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  while (!key.empty() && key.front() == ' ') key.erase(key.begin());
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // a bare word: a string
  }
  if (parsed.size() != 1 || !parsed.contains("v")) parsed = toml::table{{"v", value}};
  builder.Set(key, *parsed.get("v"), where);
}

template <typename Fn>
void WithOrigin(const Builder& builder, const std::string& section, Fn&& fn) {
  try {
    fn();
  } catch (const ParameterError& error) {
    const std::string key = section + "." + error.field();
    throw ConfigError(fmt::format("{}: {} = {} is not allowed: {}", builder.Origin(key), key,
                                  error.value(), error.allowed()));
  }
}

}  // namespace

std::string_view DefaultConfigToml() { return kDefaultToml; }

Config LoadConfig(const std::optional<std::string>& path, const std::vector<std::string>& sets) {
  Builder builder;
  if (path) {
    std::ifstream file(*path);
    if (!file) {
      throw ConfigError(fmt::format("--config {}: cannot read the file", *path));
    }
    std::stringstream text;
    text << file.rdbuf();
    toml::table table;
    try {
      table = toml::parse(text.str(), *path);
    } catch (const toml::parse_error& error) {
      throw ConfigError(
          fmt::format("{}:{}: {}", *path, error.source().begin.line, error.description()));
    }
    builder.Apply(table, *path);
  }
  for (const std::string& setting : sets) ApplySet(builder, setting);

  Config config;
  config.sensor = {.beta = DegToRad(builder.Number("sensor.beta_deg")),
                   .alpha_m = DegToRad(builder.Number("sensor.alpha_m_deg")),
                   .eps_pr = DegToRad(builder.Number("sensor.eps_pr_deg")),
                   .i_max = builder.Number("sensor.i_max")};
  WithOrigin(builder, "sensor", [&] { sensor::ValidatePyramidSensorParams(config.sensor); });
  config.estimator_name = builder.String("estimator.name");
  config.resolved = builder.Resolved();
  try {
    estimation::ValidateEstimatorName(config.estimator_name);
  } catch (const ParameterError& error) {
    throw ConfigError(fmt::format("{}: estimator.name = {} is not allowed: {}",
                                  builder.Origin("estimator.name"), error.value(),
                                  error.allowed()));
  }
  const double min_eps_pr = sensor::MinEpsPrWithoutSingleFace(config.sensor.beta);
  if (config.sensor.eps_pr < min_eps_pr) {
    config.warnings.push_back(fmt::format(
        "sensor.eps_pr_deg = {} is below arccos(cos alpha_gr * cos beta) = {:.4f} deg: a single "
        "lit face, and so recovery errors, appear below alpha_gr = {:.4f} deg",
        RadToDeg(config.sensor.eps_pr), RadToDeg(min_eps_pr),
        RadToDeg(sensor::AlphaGr(config.sensor.beta))));
  }
  return config;
}

}  // namespace heliotrope::io

#include "heliotrope/io/config_builder.h"

#include <sstream>
#include <stdexcept>

#include "heliotrope/io/format.h"

namespace heliotrope::io {
namespace {

// What the items of an array whose default is empty must look like (the default document
// alone cannot say).
const toml::array* ElementSchema(const std::string& path) {
  static const toml::table table = toml::parse(R"("initial.attitude" = [0.0]
"thrusters.custom" = [[0.0]]
faults = [{component = "cell"}]
)");
  return table[path].as_array();
}

// A --set value that is not valid TOML is a string when it is a bare word (or empty); one
// that starts like a number, array, inline table or quoted string was meant as TOML.
bool IsBareWord(std::string_view value) {
  while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
  return value.empty() ||
         std::string_view("[{\"'+-.0123456789").find(value.front()) == std::string_view::npos;
}

}  // namespace

void ApplySet(Builder& builder, const std::string& setting) {
  const std::size_t eq = setting.find('=');
  const std::string origin = fmt::format("--set '{}'", setting);
  const std::string where = fmt::format("--set '{}'", Shorten(setting));
  std::string key = eq == std::string::npos ? setting : setting.substr(0, eq);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  while (!key.empty() && key.front() == ' ') key.erase(key.begin());
  if (eq == std::string::npos || key.empty()) {
    throw ConfigError(fmt::format("{}: expected key=value, e.g. --set sensor.beta_deg=60", where));
  }
  const std::string value = setting.substr(eq + 1);
  if (value.size() > kMaxConfigBytes) {
    throw ConfigError(fmt::format("{}: {}", where, TooBig("the value", value.size())));
  }
  const auto where_line = [&](int line) {
    return line > 1 ? fmt::format("{} (line {} of the value)", where, line) : where;
  };
  const std::string text = "v = " + value;  // the same lines as the value
  CheckText(text, where_line, Shorten(key));
  toml::table parsed;
  try {
    parsed = toml::parse(text);
  } catch (const toml::parse_error& error) {
    if (!IsBareWord(value)) {
      throw ConfigError(fmt::format("{}: not valid TOML: {}",
                                    where_line(static_cast<int>(error.source().begin.line)),
                                    Shorten(error.description(), 4 * kEchoBytes)));
    }
    parsed = toml::table{{"v", value}};  // a bare word: a string
  }
  if (parsed.size() != 1 || !parsed.contains("v")) parsed = toml::table{{"v", value}};
  builder.Set(key, *parsed.get("v"), origin, where);
}



const toml::table& DefaultTable() {
  static const toml::table table = toml::parse(DefaultConfigToml(), std::string_view("default"));
  return table;
}

// The key's default, as the schema: an empty array replaced by its element schema.
const toml::node& Schema(const std::string& path, const toml::node& expected) {
  if (const auto* array = expected.as_array(); array && array->empty()) {
    if (const toml::array* schema = ElementSchema(path)) return *schema;
    throw std::logic_error("config: the default array '" + path + "' has no element schema");
  }
  return expected;
}

std::string Where(const toml::node& node, std::string_view fallback) {
  const toml::source_region& src = node.source();
  if (src.path && src.begin.line > 0) return fmt::format("{}:{}", *src.path, src.begin.line);
  return std::string(fallback);
}

// "an integer", "an array of numbers", ...; `items` gives the plural for array elements;
// `deep` = false leaves an array's items unnamed (a given array may mix types).
std::string Describe(const toml::node& node, bool items, bool deep) {
  const auto pick = [&](const char* one, const char* many) { return items ? many : one; };
  if (node.is_integer()) return pick("an integer", "integers");
  if (node.is_floating_point()) return pick("a number", "numbers");
  if (node.is_boolean()) return pick("true or false", "booleans");
  if (node.is_string()) return pick("a string", "strings");
  if (const auto* array = node.as_array()) {
    const std::string what = pick("an array", "arrays");
    return array->empty() || !deep ? what : what + " of " + Describe(*array->get(0), true);
  }
  if (node.is_table()) return pick("a table", "tables");
  return pick("a date or time", "dates or times");
}

std::string Show(const toml::node& node) {
  if (const auto* f = node.as_floating_point())
    return fmt::format("{}", f->get());  // shortest form
  if (const auto* array = node.as_array()) {
    std::string out = "[";
    for (const toml::node& item : *array) out += (out.size() > 1 ? ", " : "") + Show(item);
    return out + "]";
  }
  if (const auto* table = node.as_table()) {  // inline, keys in the table's order
    std::string out;
    for (const auto& [key, value] : *table) {
      out += fmt::format("{}{} = {}", out.empty() ? "" : ", ", key.str(), Show(value));
    }
    return "{" + out + "}";
  }
  std::ostringstream out;
  node.visit([&](const auto& value) { out << value; });
  return out.str();
}

// A value as error messages echo it: cut by Shorten (a --set value may be megabytes); a
// string cut inside its quotes.
std::string Echo(const toml::node& node) {
  if (const auto* text = node.as_string()) return Show(toml::value(Shorten(text->get())));
  return Shorten(Show(node));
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

// The value stored under the schema's type: integers become floats where floats are due.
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

std::vector<std::string> LeafKeys(const toml::table& table, const std::string& prefix) {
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

// The names directly in `table`.
std::vector<std::string> Names(const toml::table& table) {
  std::vector<std::string> names;
  for (const auto& [key, node] : table) names.emplace_back(key.str());
  return names;
}

// What may stand where the unknown key `path` stands: its table's keys, or the tables.
std::string KnownNear(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  if (dot != std::string::npos) {
    const std::string parent = path.substr(0, dot);
    if (const toml::table* table = DefaultTable().at_path(parent).as_table()) {
      return fmt::format("the keys of [{}] are {}", parent, fmt::join(Names(*table), ", "));
    }
  }
  return fmt::format("the tables are {} (see `heliotrope config`)",
                     fmt::join(Names(DefaultTable()), ", "));
}


}  // namespace heliotrope::io

#include "apps/heliotrope/sweep_grid.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <optional>
#include <set>

#include "heliotrope/io/config.h"
#include "heliotrope/io/format.h"
#include "heliotrope/sim/parameters.h"

namespace heliotrope::cli {
namespace {

// A range's last point may overshoot STOP by this many steps (so 0:1:0.1 includes 1).
constexpr double kStepTolerance = 1e-9;

std::vector<std::string> Split(std::string_view text, char separator) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find(separator, begin)) != std::string_view::npos;
       begin = end + 1) {
    parts.emplace_back(text.substr(begin, end - begin));
  }
  parts.emplace_back(text.substr(begin));
  return parts;
}

// The whole text as a finite double, or nothing.
std::optional<double> Number(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ptr != end || ec != std::errc() || !std::isfinite(value)) return {};
  return value;
}

// The shortest text that reads back as `value` (fmt's default), with no "-0".
std::string Shortest(double value) { return fmt::format("{}", value == 0.0 ? 0.0 : value); }

bool Numeric(sim::Kind kind) {
  return kind == sim::Kind::kNumber || kind == sim::Kind::kInt || kind == sim::Kind::kLong ||
         kind == sim::Kind::kUint64;
}

// The key's parameter, or a SweepError: the reader's message for an unknown key, and why
// the others cannot be swept.
const sim::Parameter& SweptParameter(std::string_view argument, const std::string& key,
                                     const std::string& first) {
  const sim::Parameter* p = sim::FindKey(key);
  if (p == nullptr) {
    try {
      io::ParseConfig(std::nullopt, "default", {key + "=" + first});
    } catch (const io::ConfigError& error) {
      throw SweepError(fmt::format("--key '{}': {}", io::Shorten(argument), error.what()));
    }
    throw SweepError(fmt::format("--key '{}': unknown key", io::Shorten(argument)));
  }
  if (key == "campaign.cases" || key == "campaign.seed") {
    throw SweepError(
        fmt::format("--key '{}': {} is the sweep's own (--cases, --seed): every point has the same",
                    io::Shorten(argument), key));
  }
  if (!Numeric(p->kind) && p->kind != sim::Kind::kBool && p->kind != sim::Kind::kString &&
      p->kind != sim::Kind::kStrings) {
    throw SweepError(fmt::format(
        "--key '{}': {} holds more than one value; a sweep takes keys of one number, integer, "
        "true/false or string, or a list of strings (each value then a one-item list)",
        io::Shorten(argument), key));
  }
  return *p;
}

std::vector<std::string> RangeValues(std::string_view argument, const sim::Parameter& p,
                                     const std::vector<std::string>& parts) {
  const auto fail = [&](const std::string& why) {
    return SweepError(fmt::format("--key '{}': {}", io::Shorten(argument), why));
  };
  if (!Numeric(p.kind)) {
    throw fail(fmt::format("{} is a {} key: give its values as a list, v1,v2,...", p.key,
                           p.kind == sim::Kind::kBool ? "true/false" : "string"));
  }
  if (parts.size() != 3) throw fail("a range is START:STOP:STEP, three numbers");
  std::optional<double> n[3];
  const char* names[3] = {"START", "STOP", "STEP"};
  for (int i = 0; i < 3; ++i) {
    n[i] = Number(parts[static_cast<std::size_t>(i)]);
    if (!n[i]) {
      throw fail(fmt::format("{} '{}' is not a number (a range is START:STOP:STEP)", names[i],
                             io::Shorten(parts[static_cast<std::size_t>(i)])));
    }
  }
  const double start = *n[0], stop = *n[1], step = *n[2];
  if (!(step > 0.0)) throw fail(fmt::format("STEP {} is not allowed: STEP > 0", parts[2]));
  if (stop < start)
    throw fail(fmt::format("STOP {} is below START {}: STOP >= START", parts[1], parts[0]));
  const double count = std::floor((stop - start) / step + kStepTolerance) + 1.0;
  if (!(count <= static_cast<double>(kMaxAxisPoints))) {
    throw fail(
        fmt::format("the range gives {:.0f} points; at most {} per key", count, kMaxAxisPoints));
  }
  std::vector<std::string> values;
  for (long i = 0; i < static_cast<long>(count); ++i) {
    values.push_back(Shortest(start + static_cast<double>(i) * step));
  }
  return values;
}

std::vector<std::string> ListValues(std::string_view argument, const sim::Parameter& p,
                                    const std::vector<std::string>& parts) {
  if (parts.size() > static_cast<std::size_t>(kMaxAxisPoints)) {
    throw SweepError(fmt::format("--key '{}': the list gives {} values; at most {} per key",
                                 io::Shorten(argument), parts.size(), kMaxAxisPoints));
  }
  std::vector<std::string> values;
  std::set<std::string> seen;
  for (const std::string& part : parts) {
    std::string value = part;
    if (value.empty()) {
      throw SweepError(
          fmt::format("--key '{}': an empty value; a list is v1,v2,...", io::Shorten(argument)));
    }
    const std::optional<double> number = Number(value);
    if (p.kind == sim::Kind::kNumber && number) value = Shortest(*number);
    if (!seen.insert(value).second) {
      throw SweepError(fmt::format("--key '{}': the value {} is given twice; each once",
                                   io::Shorten(argument), io::Shorten(part)));
    }
    values.push_back(value);
  }
  return values;
}

}  // namespace

SweepAxis ParseSweepKey(std::string_view argument) {
  const std::size_t equals = argument.find('=');
  if (equals == std::string_view::npos || equals == 0 || equals + 1 == argument.size()) {
    throw SweepError(fmt::format("--key '{}' is not allowed: KEY=START:STOP:STEP or KEY=v1,v2,...",
                                 io::Shorten(argument)));
  }
  SweepAxis axis{
      std::string(argument.substr(0, equals)), std::string(argument.substr(equals + 1)), {}};
  const bool colon = axis.spec.find(':') != std::string::npos;
  const sim::Parameter& p =
      SweptParameter(argument, axis.key, Split(axis.spec, colon ? ':' : ',').front());
  // A list of strings takes one item per value, and its items may hold a ':' (fault classes:
  // "cell:dead"); any other key with a ':' is a range.
  axis.one_item_lists = p.kind == sim::Kind::kStrings;
  const bool range = colon && !axis.one_item_lists;
  const std::vector<std::string> parts = Split(axis.spec, range ? ':' : ',');
  axis.values = range ? RangeValues(argument, p, parts) : ListValues(argument, p, parts);
  return axis;
}

std::vector<SweepAxis> ParseSweepGrid(const std::vector<std::string>& arguments) {
  if (arguments.empty()) {
    throw SweepError("--key is required: KEY=START:STOP:STEP or KEY=v1,v2,... (repeatable)");
  }
  std::vector<SweepAxis> axes;
  double points = 1.0;
  for (const std::string& argument : arguments) {
    SweepAxis axis = ParseSweepKey(argument);
    for (const SweepAxis& other : axes) {
      if (other.key == axis.key) {
        throw SweepError(fmt::format("--key '{}': {} is already swept (--key '{}'); each key once",
                                     io::Shorten(argument), axis.key,
                                     io::Shorten(other.key + "=" + other.spec)));
      }
    }
    points *= static_cast<double>(axis.values.size());
    axes.push_back(std::move(axis));
  }
  if (points > static_cast<double>(kMaxSweepPoints)) {
    throw SweepError(
        fmt::format("the grid has {:.0f} points; at most {} in all", points, kMaxSweepPoints));
  }
  return axes;
}

std::vector<std::vector<std::string>> SweepPoints(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<std::string>> points = {{}};
  for (const SweepAxis& axis : axes) {
    std::vector<std::vector<std::string>> longer;
    for (const std::vector<std::string>& point : points) {
      for (const std::string& value : axis.values) {
        longer.push_back(point);
        longer.back().push_back(value);
      }
    }
    points = std::move(longer);
  }
  return points;
}

std::vector<std::string> PointSets(const std::vector<SweepAxis>& axes,
                                   const std::vector<std::string>& values) {
  std::vector<std::string> sets;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    sets.push_back(axes[i].key + "=" +
                   (axes[i].one_item_lists ? "[" + io::JsonString(values[i]) + "]" : values[i]));
  }
  return sets;
}

std::string PointFolder(std::size_t index, const std::vector<SweepAxis>& axes,
                        const std::vector<std::string>& values) {
  std::string name = fmt::format("{:04d}", index);
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const std::size_t dot = axes[i].key.rfind('.');
    name += "_" + axes[i].key.substr(dot == std::string::npos ? 0 : dot + 1) + "=" + values[i];
  }
  for (std::size_t i = 4; i < name.size(); ++i) {
    const char c = name[i];
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '+' || c == '-' || c == '=';
    if (!safe) name[i] = '_';
  }
  return name.substr(0, 120);
}

std::string SweepDefinition(const std::vector<SweepAxis>& axes) {
  std::string text;
  for (const SweepAxis& axis : axes) {
    text += fmt::format("key = {}\nvalues =", axis.key);
    for (const std::string& value : axis.values) text += " " + io::JsonString(value);
    text += "\n";
  }
  return text;
}

}  // namespace heliotrope::cli

#include "heliotrope/io/json.h"

#include <fmt/format.h>

#include "heliotrope/io/format.h"

namespace heliotrope::io {
namespace {

void Append(const Json& value, std::string* out) {
  switch (value.type()) {
    case Json::value_t::boolean:
      *out += value.get<bool>() ? "true" : "false";
      return;
    case Json::value_t::number_integer:
      *out += fmt::format("{}", value.get<std::int64_t>());
      return;
    case Json::value_t::number_unsigned:
      *out += fmt::format("{}", value.get<std::uint64_t>());
      return;
    case Json::value_t::number_float:
      *out += JsonNumber(value.get<double>());
      return;
    case Json::value_t::string:
      *out += JsonString(value.get_ref<const std::string&>());
      return;
    case Json::value_t::array: {
      *out += '[';
      for (std::size_t k = 0; k < value.size(); ++k) {
        if (k > 0) *out += ',';
        Append(value[k], out);
      }
      *out += ']';
      return;
    }
    case Json::value_t::object: {
      *out += '{';
      bool first = true;
      for (const auto& [key, item] : value.items()) {
        if (!first) *out += ',';
        first = false;
        *out += JsonString(key);
        *out += ':';
        Append(item, out);
      }
      *out += '}';
      return;
    }
    default:  // null; binary and discarded values are never built
      *out += "null";
      return;
  }
}

}  // namespace

std::string WriteJson(const Json& value) {
  std::string out;
  Append(value, &out);
  return out;
}

}  // namespace heliotrope::io

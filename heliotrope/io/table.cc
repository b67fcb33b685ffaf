#include "heliotrope/io/table.h"

#include <fmt/format.h>

#include <iterator>

namespace heliotrope::io {

void AppendCell(const Cell& cell, std::string* out) {
  std::visit(
      [out](const auto& value) {
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return;
        } else if constexpr (std::is_same_v<T, bool>) {
          out->append(value ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          out->append(value);
        } else {
          fmt::format_to(std::back_inserter(*out), "{}", value);
        }
      },
      cell);
}

}  // namespace heliotrope::io

#include "heliotrope/io/study_csv.h"

#include <fmt/format.h>

#include <iterator>

#include "heliotrope/math/angles.h"

namespace heliotrope::io {

std::string CharacteristicCsv(const std::vector<study::CharacteristicRow>& rows) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", kCharacteristicHeader);
  for (const auto& row : rows) {
    fmt::format_to(std::back_inserter(out), "{},{},{}\n", row.alpha_deg, row.k_cos_eps1,
                   row.i1_minus_i2);
  }
  return fmt::to_string(out);
}

std::string ErrorMapCsv(const std::vector<study::ErrorMapRow>& rows) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", kErrorMapHeader);
  for (const auto& row : rows) {
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{}\n", row.alpha_deg,
                   RadToDeg(row.max_alpha_err), RadToDeg(row.max_phi_err),
                   RadToDeg(row.max_angle_err), row.lit_min, row.lit_max);
  }
  return fmt::to_string(out);
}

}  // namespace heliotrope::io

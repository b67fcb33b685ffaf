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

std::string AlbedoOrbitCsv(const study::AlbedoOrbitStudy& study) {
  fmt::memory_buffer out;
  auto degrees = [](double rad) { return rad < 0.0 ? std::string() : fmt::format("{}", RadToDeg(rad)); };
  fmt::format_to(std::back_inserter(out),
                 "t_s,sun_zenith_deg,sun_fraction,lit_visible_fraction,hold_1,hold_2,hold_3,"
                 "hold_4,hold_max,worst,dark_threshold");
  for (const std::string& e : study.estimators) {
    fmt::format_to(std::back_inserter(out), ",err_{0}_deg,err_{0}_thr_deg", e);
  }
  fmt::format_to(std::back_inserter(out), "\n");
  for (const study::AlbedoOrbitPoint& p : study.points) {
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{}", p.t_s,
                   RadToDeg(p.sun_zenith_rad), p.sun_fraction, p.lit_visible_fraction,
                   p.hold[0], p.hold[1], p.hold[2], p.hold[3], p.hold_max, p.worst,
                   study.threshold);
    for (std::size_t e = 0; e < study.estimators.size(); ++e) {
      fmt::format_to(std::back_inserter(out), ",{},{}", degrees(p.error_rad[e]),
                     degrees(p.error_threshold_rad[e]));
    }
    fmt::format_to(std::back_inserter(out), "\n");
  }
  return fmt::to_string(out);
}

}  // namespace heliotrope::io

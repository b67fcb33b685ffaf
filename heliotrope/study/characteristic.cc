#include "heliotrope/study/characteristic.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/grid.h"

namespace heliotrope::study {

std::vector<CharacteristicRow> ComputeCharacteristic(const sensor::PyramidSensor& sensor,
                                                     double step_deg) {
  if (!std::isfinite(step_deg) || !(step_deg >= kMinStepDeg) || step_deg > 180.0) {
    throw ParameterError("step_deg", fmt::format("{}", step_deg),
                         "a finite step in degrees with 0.0001 <= step <= 180");
  }
  // Count the steps so that rounding in 180/step cannot drop or add a row.
  const auto steps = static_cast<long>(std::floor(180.0 / step_deg + 1e-9));
  std::vector<CharacteristicRow> rows;
  rows.reserve(static_cast<std::size_t>(steps) + 2);
  const double i_max = sensor.params().i_max;
  auto add = [&](double alpha_deg) {
    // Signed α: the Sun on the +Z side (φ = 90°) for α ≥ 0, on the −Z side (φ = 270°) below.
    const double phi = alpha_deg >= 0.0 ? kHalfPi : 3.0 * kHalfPi;
    const sensor::Currents i =
        sensor::MeasureCurrentsAt(sensor, DegToRad(std::abs(alpha_deg)), phi);
    rows.push_back({alpha_deg, i[0] / i_max, (i[0] - i[1]) / i_max});
  };
  for (long k = 0; k <= steps; ++k) add(std::min(90.0, GridPoint(-90.0, k, step_deg)));
  if (rows.back().alpha_deg < 90.0) add(90.0);
  return rows;
}

CharacteristicSummary SummarizeCharacteristic(const std::vector<CharacteristicRow>& rows) {
  CharacteristicSummary summary{};
  bool seen_lit = false;
  summary.peak_value = -1.0;
  summary.max_difference = -1e300;
  for (const CharacteristicRow& row : rows) {
    if (!seen_lit && row.k_cos_eps1 > 0.0) {
      seen_lit = true;
      summary.first_lit_alpha_deg = row.alpha_deg;
      summary.jump_value = row.k_cos_eps1;
    }
    if (row.k_cos_eps1 > summary.peak_value) {
      summary.peak_value = row.k_cos_eps1;
      summary.peak_alpha_deg = row.alpha_deg;
    }
    if (row.i1_minus_i2 > summary.max_difference) {
      summary.max_difference = row.i1_minus_i2;
      summary.max_difference_alpha_deg = row.alpha_deg;
    }
  }
  // The grid is symmetric about 0 when the step divides 90°; pair rows from both ends.
  for (std::size_t a = 0, b = rows.size() - 1; a < b; ++a, --b) {
    if (rows[a].alpha_deg != -rows[b].alpha_deg) continue;
    summary.max_odd_residual =
        std::max(summary.max_odd_residual, std::abs(rows[a].i1_minus_i2 + rows[b].i1_minus_i2));
  }
  return summary;
}

}  // namespace heliotrope::study

#pragma once
/// The sensor's characteristic (the paper's Figs. 4 and 5): the Sun moving in the sensor's
/// XZ plane, signed α from −90° (Sun on −Z) through the boresight to +90° (Sun on +Z).

#include <vector>

#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::study {

struct CharacteristicRow {
  double alpha_deg;    ///< [deg] signed off-boresight angle in the XZ plane, −90…90
  double k_cos_eps1;   ///< [-] i1 / I_max = K·cos ε1 with the ε_PR cut-off (Fig. 4)
  double i1_minus_i2;  ///< [-] (i1 − i2) / I_max (Fig. 5)
};

/// Rows at α = −90° + k·step_deg up to and including +90° (the last row is +90° even if the
/// step does not divide 180°). Throws ParameterError ("step_deg") unless
/// 0.0001 ≤ step_deg ≤ 180.
std::vector<CharacteristicRow> ComputeCharacteristic(const sensor::PyramidSensor& sensor,
                                                     double step_deg);

/// What the characteristic shows, read off the computed rows.
struct CharacteristicSummary {
  double first_lit_alpha_deg;       ///< [deg] first α at which face 1 gives current (the jump)
  double jump_value;                ///< [-] K·cos ε1 there
  double peak_alpha_deg;            ///< [deg] α of the largest K·cos ε1
  double peak_value;                ///< [-] the largest K·cos ε1
  double max_difference;            ///< [-] the largest i1 − i2
  double max_difference_alpha_deg;  ///< [deg] where it occurs
  double max_odd_residual;          ///< [-] max |f(α) + f(−α)| for f = i1 − i2 (0: odd in α)
};

CharacteristicSummary SummarizeCharacteristic(const std::vector<CharacteristicRow>& rows);

}  // namespace heliotrope::study

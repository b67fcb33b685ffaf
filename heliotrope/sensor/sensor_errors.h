#pragma once
/// What a real sensor adds to the paper's ideal currents (docs/specification.md §2, "beyond the paper"):
/// per-face scale-factor error and bias, Gaussian noise, saturation, and ADC quantisation.
/// The noise draws come in as arguments, so the model is pure.
///
/// i_n = clamp(I_ideal,n (1 + scale_n) + bias_n + σ·z_n, 0, I_max), then, with an ADC of
/// b bits over [0, I_max], rounded to the nearest of its 2^b − 1 steps; a reading below the
/// dark threshold is reported as 0, so that bias and noise on an unlit cell do not look like
/// Sun (the estimators start only when a current is non-zero). Saturation at
/// [0, I_max] is the channel's: a photocell gives no negative current and the electronics
/// clip at full scale, so the readings always pass the estimators' range check.

#include <array>

#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::sensor {

struct SensorErrors {
  std::array<double, 4> scale = {0, 0, 0, 0};  ///< [-] relative scale-factor error per face
  std::array<double, 4> bias = {0, 0, 0, 0};   ///< [current unit] bias per face
  double noise_sigma = 0.0;                    ///< [current unit] σ of white noise per reading
  int adc_bits = 0;                            ///< ADC resolution; 0: no ADC (analog)
  double dark_threshold = 0.0;                 ///< [current unit] readings below it read 0
};

/// Throws ParameterError unless every value is finite, σ ≥ 0, threshold ≥ 0, 0 ≤ bits ≤ 24,
/// and every scale factor is > −1.
void ValidateSensorErrors(const SensorErrors& errors);

/// True when the errors change nothing.
bool IsIdeal(const SensorErrors& errors);

/// The readings for ideal currents `ideal` and one standard-normal draw per face.
Currents ApplySensorErrors(const PyramidSensor& sensor, const SensorErrors& errors,
                           const Currents& ideal, const std::array<double, 4>& standard_normal);

}  // namespace heliotrope::sensor

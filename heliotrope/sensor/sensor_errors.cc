#include "heliotrope/sensor/sensor_errors.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "heliotrope/core/parameter_error.h"

namespace heliotrope::sensor {

void ValidateSensorErrors(const SensorErrors& e) {
  for (int n = 0; n < 4; ++n) {
    if (!std::isfinite(e.scale[n]) || !(e.scale[n] > -1.0)) {
      throw ParameterError("scale", fmt::format("{}", e.scale[n]),
                           "a finite relative error > -1 per face");
    }
    if (!std::isfinite(e.bias[n]))
      throw ParameterError("bias", "non-finite", "a finite bias per face");
  }
  if (!std::isfinite(e.noise_sigma) || e.noise_sigma < 0.0) {
    throw ParameterError("noise_sigma", fmt::format("{}", e.noise_sigma), "a finite sigma >= 0");
  }
  if (!std::isfinite(e.dark_threshold) || e.dark_threshold < 0.0) {
    throw ParameterError("dark_threshold", fmt::format("{}", e.dark_threshold),
                         "a finite current >= 0");
  }
  if (e.adc_bits < 0 || e.adc_bits > 24) {
    throw ParameterError("adc_bits", fmt::format("{}", e.adc_bits), "an integer 0..24 (0: no ADC)");
  }
}

bool IsIdeal(const SensorErrors& e) {
  for (int n = 0; n < 4; ++n) {
    if (e.scale[n] != 0.0 || e.bias[n] != 0.0) return false;
  }
  return e.noise_sigma == 0.0 && e.adc_bits == 0 && e.dark_threshold == 0.0;
}

Currents ApplySensorErrors(const PyramidSensor& sensor, const SensorErrors& e,
                           const Currents& ideal, const std::array<double, 4>& z) {
  const double full_scale = sensor.params().i_max;
  const double steps = e.adc_bits > 0 ? std::ldexp(1.0, e.adc_bits) - 1.0 : 0.0;
  Currents out{};
  for (int n = 0; n < 4; ++n) {
    // A dark face (zero ideal current, the ε_PR cut-off or the Sun out of view) still reads
    // its bias and noise: the channel is there whether or not the cell is lit.
    double i = ideal[n] * (1.0 + e.scale[n]) + e.bias[n] + e.noise_sigma * z[n];
    i = std::clamp(i, 0.0, full_scale);
    if (steps > 0.0) i = std::round(i / full_scale * steps) * (full_scale / steps);
    out[n] = i < e.dark_threshold ? 0.0 : i;
  }
  return out;
}

}  // namespace heliotrope::sensor

#pragma once
/// Estimators side by side (`heliotrope compare`): for each estimator, each band of α
/// (0–α_gr, α_gr–α_M, α_M–90°) and each condition (ideal currents; with noise and ADC
/// quantisation), the largest and the 95th-percentile angle error over a grid of directions.

#include <cstdint>
#include <string>
#include <vector>

#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sensor/sensor_errors.h"

namespace heliotrope::study {

struct CompareOptions {
  double alpha_step_deg = 0.5;  ///< [deg] grid over α ∈ [0, 90)
  double phi_step_deg = 0.5;    ///< [deg] grid over φ ∈ [0, 360)
  double noise = 0.002;         ///< [× I_max] σ of the noise in the noisy condition
  int adc_bits = 12;            ///< ADC of the noisy condition (0: none)
  std::uint64_t seed = 1;       ///< noise draws: point k of a row draws from (seed, row, k)
  int threads = 1;
};

struct CompareRow {
  std::string estimator;
  std::string condition;  ///< "ideal" or "noisy"
  double alpha_lo_deg, alpha_hi_deg;
  long points;  ///< grid points with an estimate
  double max_err_deg;
  double p95_err_deg;
};

/// Throws ParameterError for a bad grid, noise, bits, thread count or estimator name.
std::vector<CompareRow> CompareEstimators(const sensor::PyramidSensor& sensor,
                                          const std::vector<std::string>& estimators,
                                          const CompareOptions& options);

}  // namespace heliotrope::study

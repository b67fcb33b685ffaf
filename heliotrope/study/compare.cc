#include "heliotrope/study/compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "heliotrope/core/parallel.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"
#include "heliotrope/stats/statistics.h"
#include "heliotrope/study/grid.h"

namespace heliotrope::study {

std::vector<CompareRow> CompareEstimators(const sensor::PyramidSensor& sensor,
                                          const std::vector<std::string>& estimators,
                                          const CompareOptions& o) {
  CheckGridValue("alpha_step_deg", o.alpha_step_deg,
                 o.alpha_step_deg >= 0.01 && o.alpha_step_deg <= 90.0,
                 "a step in degrees, 0.01..90");
  CheckGridValue("phi_step_deg", o.phi_step_deg, o.phi_step_deg >= 0.01 && o.phi_step_deg <= 360.0,
                 "a step in degrees, 0.01..360");
  CheckGridValue("noise", o.noise, o.noise >= 0.0 && o.noise < 1.0,
                 "a sigma in units of I_max, 0 <= noise < 1");
  CheckGridValue("adc_bits", o.adc_bits, o.adc_bits >= 0 && o.adc_bits <= 24, "0..24 (0: no ADC)");
  CheckThreads(o.threads);
  for (const auto& name : estimators) estimation::ValidateEstimatorName(name);

  const auto& p = sensor.params();
  const double bands[4] = {0.0, RadToDeg(sensor::AlphaGr(p.beta)), RadToDeg(p.alpha_m), 90.0};
  const long n_alpha = CountBelow(90.0, o.alpha_step_deg);
  const long n_phi = CountBelow(360.0, o.phi_step_deg);
  sensor::SensorErrors noisy;
  noisy.noise_sigma = o.noise * p.i_max;
  noisy.adc_bits = o.adc_bits;
  noisy.dark_threshold = 3.0 * o.noise * p.i_max;  // unlit cells must not look lit

  std::vector<CompareRow> rows;
  for (const auto& name : estimators) {
    const auto estimator = estimation::MakeEstimator(name, sensor);
    for (int condition = 0; condition < 2; ++condition) {
      // errors[band] over the whole grid; rows of α are shared among the threads.
      std::vector<std::vector<double>> per_row(static_cast<std::size_t>(n_alpha));
      ParallelFor(n_alpha, o.threads, [&](long k) {
        const double alpha = DegToRad(GridPoint(0.0, k, o.alpha_step_deg));
        Rng rng(MixSeed(o.seed, static_cast<std::uint64_t>(k)));
        auto& errors = per_row[static_cast<std::size_t>(k)];
        for (long j = 0; j < n_phi; ++j) {
          const Eigen::Vector3d sun =
              SunFromAngles(alpha, DegToRad(GridPoint(0.0, j, o.phi_step_deg)));
          sensor::Currents i = sensor::MeasureCurrents(sensor, sun);
          if (condition == 1) {
            const std::array<double, 4> z{rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
            i = sensor::ApplySensorErrors(sensor, noisy, i, z);
          }
          const estimation::SunEstimate e = estimator->Estimate(i);
          errors.push_back(e.ok() ? AngleBetween(e.sun_S, sun) : -1.0);
        }
      });
      for (int b = 0; b < 3; ++b) {
        std::vector<double> band;
        for (long k = 0; k < n_alpha; ++k) {
          const double a = GridPoint(0.0, k, o.alpha_step_deg);
          if (a < bands[b] || a >= bands[b + 1]) continue;
          for (double err : per_row[static_cast<std::size_t>(k)]) {
            if (err >= 0.0) band.push_back(err);
          }
        }
        CompareRow row{name,         condition == 0 ? "ideal" : "noisy", bands[b],
                       bands[b + 1], static_cast<long>(band.size()),     0.0,
                       0.0};
        if (!band.empty()) {
          const stats::Distribution d = stats::Describe(band);  // the campaign's percentiles
          row.max_err_deg = RadToDeg(d.max);
          row.p95_err_deg = RadToDeg(d.p95);
        }
        rows.push_back(row);
      }
    }
  }
  return rows;
}

}  // namespace heliotrope::study

#pragma once
/// Descriptive statistics of a sample: a proportion with its Wilson 95% interval, and a
/// distribution's mean and percentiles. The campaign (docs/specification.md §6) summarises its
/// success rate, acquisition times and fuel with them; `compare` its angle errors.

#include <optional>
#include <vector>

namespace heliotrope::stats {

struct Proportion {
  long successes = 0;
  long trials = 0;
  double rate = 0.0;  ///< successes / trials (0 with no trials)
  double low = 0.0;   ///< Wilson score interval, 95% (z = 1.959964)
  double high = 0.0;
};

Proportion WilsonInterval(long successes, long trials);

struct Distribution {
  long count = 0;
  double mean = 0.0, median = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
};

/// Mean, and percentiles by linear interpolation between order statistics (numpy's default);
/// all zero for no values.
Distribution Describe(std::vector<double> values);

/// The q-quantile (0 <= q <= 1) of `sorted` (ascending, not empty) by linear interpolation
/// between order statistics, as numpy.percentile does by default.
double Quantile(const std::vector<double>& sorted, double q);

}  // namespace heliotrope::stats

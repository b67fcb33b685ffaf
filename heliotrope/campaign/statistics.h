#pragma once
/// The campaign's statistics (docs/specification.md §6): the success rate with its Wilson 95% interval and
/// distributions of acquisition time and fuel.

#include <optional>
#include <vector>

namespace heliotrope::campaign {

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

}  // namespace heliotrope::campaign

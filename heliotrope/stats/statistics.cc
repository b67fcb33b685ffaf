#include "heliotrope/stats/statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace heliotrope::stats {

Proportion WilsonInterval(long successes, long trials) {
  Proportion p{successes, trials};
  if (trials <= 0) return p;
  const double n = static_cast<double>(trials);
  const double z = 1.959963984540054;
  const double phat = static_cast<double>(successes) / n;
  const double denom = 1.0 + z * z / n;
  const double center = (phat + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(phat * (1.0 - phat) / n + z * z / (4.0 * n * n)) / denom;
  p.rate = phat;
  p.low = std::max(0.0, center - half);
  p.high = std::min(1.0, center + half);
  return p;
}

double Quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Distribution Describe(std::vector<double> values) {
  Distribution d;
  d.count = static_cast<long>(values.size());
  if (values.empty()) return d;
  std::sort(values.begin(), values.end());
  d.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  d.median = Quantile(values, 0.5);
  d.p95 = Quantile(values, 0.95);
  d.p99 = Quantile(values, 0.99);
  d.max = values.back();
  return d;
}

}  // namespace heliotrope::stats

#include "heliotrope/dynamics/gyro.h"

#include <fmt/format.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/core/parameter_ranges.h"

namespace heliotrope::dynamics {

void ValidateGyroParams(const GyroParams& p) { sim::CheckRanges(sim::Group::kGyro, &p); }

Eigen::Vector3d MeasureRate(const GyroParams& p, const Eigen::Vector3d& w_B,
                            const Eigen::Vector3d& standard_normal) {
  Eigen::Vector3d w =
      w_B + p.bias_rad_s + (p.arw_rad_sqrt_s / std::sqrt(p.sample_period_s)) * standard_normal;
  if (p.quantum_rad_s > 0.0) w = (w / p.quantum_rad_s).array().round().matrix() * p.quantum_rad_s;
  return w;
}

bool IsIdeal(const GyroParams& p) {
  return p.bias_rad_s.isZero(0.0) && p.arw_rad_sqrt_s == 0.0 && p.quantum_rad_s == 0.0;
}

}  // namespace heliotrope::dynamics

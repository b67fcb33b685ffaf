#include "heliotrope/dynamics/gyro.h"

#include <fmt/format.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::dynamics {

void ValidateGyroParams(const GyroParams& p) {
  if (!p.bias_rad_s.allFinite()) {
    const Eigen::Vector3d deg_h = p.bias_rad_s * (RadToDeg(1.0) * 3600.0);
    throw ParameterError("bias_deg_h", fmt::format("[{}, {}, {}]", deg_h.x(), deg_h.y(), deg_h.z()),
                         "three finite numbers in deg/h");
  }
  if (!std::isfinite(p.arw_rad_sqrt_s) || p.arw_rad_sqrt_s < 0.0) {
    throw ParameterError("arw_deg_sqrt_h", fmt::format("{}", RadToDeg(p.arw_rad_sqrt_s) * 60.0),
                         "a finite angle random walk >= 0 in deg/sqrt(h)");
  }
  if (!std::isfinite(p.quantum_rad_s) || p.quantum_rad_s < 0.0) {
    throw ParameterError("quantisation_deg_s", fmt::format("{}", RadToDeg(p.quantum_rad_s)),
                         "a finite resolution >= 0 in deg/s (0: none)");
  }
  if (!std::isfinite(p.sample_period_s) || !(p.sample_period_s > 0.0)) {
    throw ParameterError("sample_period_s", fmt::format("{}", p.sample_period_s),
                         "a finite period > 0 in s");
  }
}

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

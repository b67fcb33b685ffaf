#pragma once
/// The angular-rate sensor (gyro), docs/specification.md §4: constant bias, white rate noise (angle random
/// walk), quantisation, and a sample period. The noise sample comes in as an argument (a
/// standard normal draw per axis), so the model is pure and deterministic.

#include <Eigen/Core>

namespace heliotrope::dynamics {

struct GyroParams {
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();  ///< [rad/s] constant bias per axis
  double arw_rad_sqrt_s = 0.0;   ///< [rad/√s] angle random walk; σ per sample = ARW / √period
  double quantum_rad_s = 0.0;    ///< [rad/s] output resolution; 0: none
  double sample_period_s = 0.1;  ///< [s] > 0
};

/// Throws ParameterError naming the member, its value and range in SI unless every value is
/// in the range of its row of sim::Parameters(): finite, ARW and quantum ≥ 0, the period in
/// (0, sim::kMaxTimeS].
void ValidateGyroParams(const GyroParams& params);

/// The measured rate for the true body rate `w_B` and one standard-normal draw per axis.
Eigen::Vector3d MeasureRate(const GyroParams& params, const Eigen::Vector3d& w_B,
                            const Eigen::Vector3d& standard_normal);

/// True when the gyro is ideal (no bias, noise or quantisation).
bool IsIdeal(const GyroParams& params);

}  // namespace heliotrope::dynamics

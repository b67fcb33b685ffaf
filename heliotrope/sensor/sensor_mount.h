#pragma once
/// Where the sensor sits on the body, eq. (7) of the paper (docs/specification.md §1): the
/// rotation R_BS from the sensor frame S to the body frame B, v_B = R_BS v_S. The sensor's
/// true frame may differ from this nominal one by a misalignment (sim::Scenario).

#include <Eigen/Core>

namespace heliotrope::sensor {

/// The default mounting of eq. (7): rows (0 0 1), (0 1 0), (−1 0 0); SF +X is BF −Z.
Eigen::Matrix3d DefaultMounting();

struct SensorMount {
  Eigen::Matrix3d R_BS = DefaultMounting();  ///< [-] eq. (7): S to B, a proper rotation
};

/// Throws ParameterError ("R_BS", the matrix row by row) unless R_BS is a proper rotation
/// (orthonormal, determinant +1, to 1e-9).
void ValidateSensorMount(const SensorMount& mount);

}  // namespace heliotrope::sensor

#include "heliotrope/sensor/sensor_mount.h"

#include <fmt/format.h>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/rotation.h"

namespace heliotrope::sensor {

Eigen::Matrix3d DefaultMounting() {
  Eigen::Matrix3d r;
  r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  return r;
}

void ValidateSensorMount(const SensorMount& mount) {
  if (!IsProperRotation(mount.R_BS)) {
    throw ParameterError(
        "R_BS", fmt::format("[{}]", fmt::join(mount.R_BS.reshaped<Eigen::RowMajor>(), ", ")),
        "an orthonormal matrix with determinant +1 (row by row)");
  }
}

}  // namespace heliotrope::sensor

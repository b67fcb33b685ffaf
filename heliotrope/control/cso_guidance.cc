#include "heliotrope/control/cso_guidance.h"

#include <algorithm>
#include <cmath>

#include "heliotrope/math/angles.h"
#include "heliotrope/math/rotation.h"

namespace heliotrope::control {

CsoError ComputeCsoError(const Eigen::Vector3d& e_meas_B, const Eigen::Vector3d& e_target_B) {
  const double c = std::clamp(e_meas_B.dot(e_target_B), -1.0, 1.0);  // eq. (12)
  const double half_cos = std::sqrt(0.5 * (1.0 + c));                // cos(α_c/2) ≥ 0
  const double half_sin = std::sqrt(0.5 * (1.0 - c));                // sin(α_c/2) ≥ 0
  const Eigen::Vector3d cross = e_meas_B.cross(e_target_B);          // eq. (11): e sin α_c
  Eigen::Vector3d q_v;
  if (half_cos > 1e-8) {
    q_v = cross / (2.0 * half_cos);  // e sin α_c / (2 cos α_c/2) = e sin α_c/2
  } else {
    // Opposite vectors: any axis perpendicular to the target.
    Eigen::Vector3d axis = e_target_B.unitOrthogonal();
    q_v = half_sin * axis;
  }
  CsoError out;
  out.q_c = Eigen::Quaterniond(half_cos, q_v.x(), q_v.y(), q_v.z());
  out.q_c.normalize();
  out.alpha_c = 2.0 * std::atan2(half_sin, half_cos);
  out.sigma = Mrp(out.q_c);
  return out;
}

}  // namespace heliotrope::control

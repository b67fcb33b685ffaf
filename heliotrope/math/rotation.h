#pragma once
/// Rotations: quaternion kinematics, modified Rodrigues parameters, proper-rotation checks.
///
/// Quaternions are Eigen::Quaterniond, Hamilton convention, q_NB mapping B to N
/// (v_N = q_NB * v_B). Serialised scalar first (w, x, y, z); Eigen's coeffs() is (x, y, z, w).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace heliotrope {

/// q̇ = ½ q ⊗ (0, ω), with ω the body rate in B; returned as the four coefficients'
/// derivatives in Eigen's (x, y, z, w) order.
inline Eigen::Vector4d QuaternionRate(const Eigen::Quaterniond& q_NB, const Eigen::Vector3d& w_B) {
  const Eigen::Quaterniond dq = q_NB * Eigen::Quaterniond(0.0, w_B.x(), w_B.y(), w_B.z());
  return 0.5 * dq.coeffs();
}

/// Modified Rodrigues parameters σ = q_v / (1 + q_0) of the shorter rotation (q and −q are
/// the same attitude; the one with q_0 ≥ 0 gives |σ| ≤ 1).
inline Eigen::Vector3d Mrp(const Eigen::Quaterniond& q) {
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  return sign * q.vec() / (1.0 + sign * q.w());
}

/// True when R is orthonormal with determinant +1, to `tolerance` per entry of RᵀR − I.
inline bool IsProperRotation(const Eigen::Matrix3d& R, double tolerance = 1e-9) {
  return R.allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tolerance &&
         R.determinant() > 0.0;
}

}  // namespace heliotrope

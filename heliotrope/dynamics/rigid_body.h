#pragma once
/// The spacecraft as a rigid body (docs/specification.md §4): Euler's equations J ω̇ = −ω × Jω + τ and the
/// quaternion kinematics q̇ = ½ q ⊗ (0, ω), integrated by classical RK4 with the torque held
/// constant over each (sub)step; |q| is renormalised after every step.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace heliotrope::dynamics {

/// Attitude and rate: q_NB (B to N, unit) and ω_NB_B, B's rate in N expressed in B [rad/s].
struct BodyState {
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_NB_B = Eigen::Vector3d::Zero();
};

/// A validated inertia tensor and its inverse. Immutable; share across threads.
class RigidBody {
 public:
  /// Throws ParameterError ("inertia_kg_m2") unless `inertia_kg_m2` (body frame, about the
  /// centre of mass) is finite, symmetric (to 1e-9 relative) and positive definite.
  explicit RigidBody(const Eigen::Matrix3d& inertia_kg_m2);

  const Eigen::Matrix3d& inertia() const { return inertia_; }  ///< [kg·m²]
  const Eigen::Matrix3d& inverse_inertia() const { return inverse_inertia_; }

  /// ω̇ from Euler's equations for body torque `torque_B` [N·m].
  Eigen::Vector3d AngularAcceleration(const Eigen::Vector3d& w_B,
                                      const Eigen::Vector3d& torque_B) const {
    return inverse_inertia_ * (torque_B - w_B.cross(inertia_ * w_B));
  }

  /// [J] rotational kinetic energy ½ ωᵀJω.
  double KineticEnergy(const BodyState& state) const {
    return 0.5 * state.w_NB_B.dot(inertia_ * state.w_NB_B);
  }
  /// [N·m·s] angular momentum in N: q_NB (J ω).
  Eigen::Vector3d AngularMomentumN(const BodyState& state) const {
    return state.q_NB * (inertia_ * state.w_NB_B);
  }

 private:
  Eigen::Matrix3d inertia_;
  Eigen::Matrix3d inverse_inertia_;
};

/// One RK4 step of length h_s [s] with constant body torque; the quaternion is renormalised.
BodyState Rk4Step(const RigidBody& body, const BodyState& state, const Eigen::Vector3d& torque_B,
                  double h_s);

}  // namespace heliotrope::dynamics

#include "heliotrope/dynamics/rigid_body.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/rotation.h"

namespace heliotrope::dynamics {

RigidBody::RigidBody(const Eigen::Matrix3d& inertia_kg_m2) : inertia_(inertia_kg_m2) {
  const auto fail = [&](const char* why) {
    throw ParameterError(
        "inertia_kg_m2",
        fmt::format("[{}]", fmt::join(inertia_kg_m2.reshaped<Eigen::RowMajor>(), ", ")), why);
  };
  if (!inertia_.allFinite()) fail("nine finite numbers, row by row, in kg·m²");
  const double scale = inertia_.cwiseAbs().maxCoeff();
  if ((inertia_ - inertia_.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    fail("a symmetric matrix (J = Jᵀ)");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia_);
  if (!(eigen.eigenvalues().minCoeff() > 0.0)) fail("a positive definite matrix");
  inverse_inertia_ = inertia_.inverse();
}

namespace {

struct Derivative {
  Eigen::Vector4d q;  // Eigen coefficient order (x, y, z, w)
  Eigen::Vector3d w;
};

Derivative Evaluate(const RigidBody& body, const Eigen::Vector4d& q, const Eigen::Vector3d& w,
                    const Eigen::Vector3d& torque_B) {
  return {QuaternionRate(Eigen::Quaterniond(q), w), body.AngularAcceleration(w, torque_B)};
}

}  // namespace

BodyState Rk4Step(const RigidBody& body, const BodyState& state, const Eigen::Vector3d& torque_B,
                  double h_s) {
  const Eigen::Vector4d q0 = state.q_NB.coeffs();
  const Eigen::Vector3d& w0 = state.w_NB_B;
  const Derivative k1 = Evaluate(body, q0, w0, torque_B);
  const Derivative k2 = Evaluate(body, q0 + 0.5 * h_s * k1.q, w0 + 0.5 * h_s * k1.w, torque_B);
  const Derivative k3 = Evaluate(body, q0 + 0.5 * h_s * k2.q, w0 + 0.5 * h_s * k2.w, torque_B);
  const Derivative k4 = Evaluate(body, q0 + h_s * k3.q, w0 + h_s * k3.w, torque_B);
  BodyState next;
  next.q_NB.coeffs() = q0 + (h_s / 6.0) * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
  next.q_NB.normalize();
  next.w_NB_B = w0 + (h_s / 6.0) * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w);
  return next;
}

}  // namespace heliotrope::dynamics

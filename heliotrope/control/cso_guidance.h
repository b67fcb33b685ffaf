#pragma once
/// The CSO guidance of the paper, eqs. (7)-(14): from the recovered sun vector to the
/// attitude error the control law acts on.
///
/// (10) e_meas_B = R_BS e_meas_S; (11) e = e_meas_B × e_target_B, normalised;
/// (12) cos α_c = e_meas_B · e_target_B; (13) q_c = (cos α_c/2, e sin α_c/2), the half-angle
/// sine and cosine from the cosine of the whole angle; (14) q_T = (1, 0, 0, 0).
/// q_c maps body coordinates to those of the target attitude, as q_NB maps B to N (it takes
/// e_meas onto e_target): it is the body's attitude error, q_T⁻¹ ⊗ q_c = q_c, and its modified
/// Rodrigues parameters σ = q_v / (1 + q_0) = e tan(α_c/4) go into a PD law τ = −K_p σ − K_d ω,
/// which turns the body about −e, bringing e_target onto the Sun.

#include <Eigen/Core>
#include <Eigen/Geometry>


namespace heliotrope::control {

struct CsoError {
  Eigen::Quaterniond q_c = Eigen::Quaterniond::Identity();  ///< eq. (13): unit, q_0 ≥ 0
  double alpha_c = 0.0;                                     ///< [rad] eq. (12), in [0, π]
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  ///< modified Rodrigues parameters of q_c
};

/// Eqs. (11)-(13) for unit vectors in B. The half-angle formula q_v = (e_meas × e_target) /
/// (2 cos(α_c/2)) needs no normalisation and is exact as α_c → 0; for α_c = 180° (never the
/// case in the paper, α_c ≤ 90°) the axis is undefined and any perpendicular is taken.
CsoError ComputeCsoError(const Eigen::Vector3d& e_meas_B, const Eigen::Vector3d& e_target_B);

}  // namespace heliotrope::control

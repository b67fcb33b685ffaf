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

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::control {

/// The default mounting of eq. (7): rows (0 0 1), (0 1 0), (−1 0 0); SF +X is BF −Z.
Eigen::Matrix3d DefaultMounting();

struct CsoError {
  Eigen::Quaterniond q_c = Eigen::Quaterniond::Identity();  ///< eq. (13): unit, q_0 ≥ 0
  double alpha_c = 0.0;                                     ///< [rad] eq. (12), in [0, π]
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  ///< modified Rodrigues parameters of q_c
};

/// Eqs. (11)-(13) for unit vectors in B. The half-angle formula q_v = (e_meas × e_target) /
/// (2 cos(α_c/2)) needs no normalisation and is exact as α_c → 0; for α_c = 180° (never the
/// case in the paper, α_c ≤ 90°) the axis is undefined and any perpendicular is taken.
CsoError ComputeCsoError(const Eigen::Vector3d& e_meas_B, const Eigen::Vector3d& e_target_B);

/// The sun vector the guidance steers by, and whether it is the estimator's own.
struct GuidanceVector {
  Eigen::Vector3d sun_S;  ///< [-] unit, in S
  bool consistent;        ///< the estimate reproduces all four readings
};

/// Our guard against the recovery's gross errors (the paper leaves its controller to its
/// ref. [6]): an estimate is used as it is when the sensor model, fed with it, gives back the
/// measured currents (each within `tolerance`·I_max) — true wherever the recovery is exact,
/// and also for the two-fold mirror ambiguity just above α_gr, whose errors shrink as the turn
/// proceeds. Otherwise (the shaded band above α_M, where the two-face root can land on the
/// far side of the boresight) the guidance steers by Σ i_n n_n, the current-weighted mean of
/// the lit faces' normals, which always points into the lit faces' quadrant; the turn is
/// rate-limited, so only its direction matters until the estimate becomes consistent.
/// `estimate` must be ok. This is the plain model's miss, not estimation::ModelResidual: a
/// face that noise put on the other side of its cut-off counts here (the estimate is then
/// not steered by for that cycle), where the estimators' consistency check lets it fit.
GuidanceVector SelectGuidanceVector(const sensor::PyramidSensor& sensor,
                                    const sensor::Currents& currents,
                                    const estimation::SunEstimate& estimate, double tolerance);

}  // namespace heliotrope::control

#pragma once
/// The gyro-aided tracking estimator (docs/specification.md §3, "beyond the paper"). Each cycle it propagates
/// its last estimate with the measured body rate (the Sun is fixed in N, so in S it turns at
/// −ω_S = −R_SB ω_B), then uses the model-inverting snapshot to correct it:
/// - a unique snapshot replaces the prediction;
/// - ambiguous candidates (the mirror fits just above α_gr): the one nearest the prediction;
/// - one lit face (an arc of fits): the prediction moved onto the arc by Newton steps on
///   K(α) n_a·s = i_a / I_max, kept if the neighbours stay dark, else the nearer arc end.
/// It starts from the snapshot's pick, and resets to it when the Sun is lost (no estimate,
/// bad currents, or a reading the snapshot finds inconsistent: not steered by, the status is
/// passed on) or when the correction is further than `reset_angle` from the prediction. A
/// correction that misses the readings by more than the consistency tolerance (ModelResidual)
/// gives way to the snapshot's pick, so an ok estimate always fits within it.

#include "heliotrope/estimation/model_estimator.h"

namespace heliotrope::estimation {

struct TrackingState {
  bool valid = false;  ///< a track exists
  Eigen::Vector3d sun_S{1, 0, 0};
  long resets = 0;  ///< times the track restarted from the snapshot (the first start included)
};

class TrackingEstimator {
 public:
  /// `consistency_tolerance` [× I_max]: the snapshot's (ModelEstimator);
  /// `reset_angle_rad`: the largest correction still treated as tracking (default 5°).
  TrackingEstimator(const sensor::PyramidSensor& sensor, const Eigen::Matrix3d& R_BS,
                    double consistency_tolerance = kDefaultConsistencyTolerance,
                    double reset_angle_rad = 0.08726646259971647, double tolerance = 1e-9);

  /// One cycle: `w_B` [rad/s] the measured body rate over the last `dt_s`. Allocation-free.
  SunEstimate Update(const sensor::Currents& currents, const Eigen::Vector3d& w_B, double dt_s,
                     TrackingState* state) const;

 private:
  Eigen::Vector3d OntoArc(const Eigen::Vector3d& p, int face, double g) const;

  sensor::PyramidSensor sensor_;
  ModelEstimator model_;
  Eigen::Matrix3d R_SB_;
  double reset_angle_;
};

}  // namespace heliotrope::estimation

#pragma once
/// The gyro-aided tracking estimator (docs/specification.md §3, "beyond the paper"). Each cycle it
/// propagates its last estimate with the measured body rate (the Sun is fixed in N, so in S it
/// turns at −ω_S; the caller gives ω_S = R_SB ω_B, for the sensor's mount), then uses the
/// model-inverting snapshot to correct it:
/// - a unique snapshot replaces the prediction;
/// - ambiguous candidates (the mirror fits just above α_gr): the one nearest the prediction;
/// - one lit face (an arc of fits): the prediction moved onto the arc by Newton steps on
///   K(α) n_a·s = i_a / I_max, kept if the neighbours stay dark, else the nearer arc end.
/// It starts from the snapshot's pick, and resets to it when the Sun is lost (no estimate,
/// bad currents, or a reading the snapshot finds inconsistent: not steered by, the status is
/// passed on) or when the correction is further than `reset_angle` from the prediction. A
/// correction that misses the readings by more than the consistency tolerance (ModelResidual)
/// gives way to the snapshot's pick, so an ok estimate always fits within it.
///
/// Coasting through an eclipse: when no face is lit (or no direction fits the reading but the
/// track's Sun dimmed by a common factor does, as in a penumbra) but the track, propagated,
/// lies at α ≤ α_gr — where every face would
/// be lit, so the darkness cannot be the Sun leaving the field of view — the track goes on
/// being propagated with the gyro and is returned with status kCoasting, for at most
/// `coast_max_s` in a row; then, or when the propagated Sun leaves α ≤ α_gr, the Sun is lost as
/// above. The estimator is immutable; the track is the run's EstimatorState.
///
/// From three cells (Reading::excluded_face 0…3) every step is the same with the excluded
/// face left out: the snapshot is the model's three-cell estimate, the arc and the dimming
/// checks and the correction's residual ignore that face, and the track goes on across a
/// change of the excluded face (docs/estimators.md, "Three cells and a faulty cell").

#include "heliotrope/estimation/model_estimator.h"

namespace heliotrope::estimation {

/// The track an EstimatorState holds, under its earlier name.
using TrackingState = EstimatorState;

/// [s] The default longest coast: longer than the longest lunar eclipse at 100 km (~48 min).
inline constexpr double kDefaultCoastMaxS = 3600.0;

class TrackingEstimator final : public SunEstimator {
 public:
  /// `consistency_tolerance` [× I_max]: the snapshot's (ModelEstimator);
  /// `reset_angle_rad`: the largest correction still treated as tracking (default 5°);
  /// `coast_max_s` [s]: the longest coast without a reading (> 0).
  explicit TrackingEstimator(const sensor::PyramidSensor& sensor,
                             double consistency_tolerance = kDefaultConsistencyTolerance,
                             double reset_angle_rad = 0.08726646259971647, double tolerance = 1e-9,
                             double coast_max_s = kDefaultCoastMaxS);

  /// A single reading, no history: the snapshot (ModelEstimator's estimate).
  using SunEstimator::Estimate;
  SunEstimate Estimate(const sensor::Currents& currents) const override;
  /// One cycle: the track in `state` propagated by `reading.w_S` [rad/s] over
  /// `reading.dt_s`, then corrected by the reading. Allocation-free.
  SunEstimate Update(const Reading& reading, EstimatorState* state) const override;
  std::string_view name() const override { return "tracking"; }
  double coast_max_s() const { return coast_max_s_; }

 private:
  Eigen::Vector3d OntoArc(const Eigen::Vector3d& p, int face, double g) const;
  // `excluded`: the face left out (three cells), or -1.
  Eigen::Vector3d Correct(const sensor::Currents& currents, const SunEstimate& snap,
                          const Eigen::Vector3d& predicted, int excluded) const;
  bool DimmedAt(const sensor::Currents& currents, const Eigen::Vector3d& p, int excluded) const;
  SunEstimate EstimateThreeCells(const sensor::Currents& currents,
                                 int excluded_face) const override;
  bool Coast(const Reading& reading, EstimatorState* state, SunEstimate* snap) const;

  sensor::PyramidSensor sensor_;
  ModelEstimator model_;
  double reset_angle_;
  double cos_alpha_gr_;  // cos α_gr: the track coasts only at α ≤ α_gr
  double coast_max_s_;
};

}  // namespace heliotrope::estimation

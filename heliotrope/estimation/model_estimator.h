#pragma once
/// The model-inverting snapshot estimator (docs/specification.md §3, "beyond the paper"): it uses
/// what the sensor model knows — the shading K(α), the ε_PR cut-off and the faces that read zero —
/// and returns every direction consistent with all four readings.
///
/// - 3 or 4 lit faces: K scales every lit current alike, so the direction of the (least-
///   squares) solution of n_n · v = i_n / I_max is the answer: unique.
/// - 2 lit faces a, b (adjacent, u_a ⟂ u_b their azimuth directions): for X = cos α the lit
///   equations give w = (Y, Z) = c_a u_a + c_b u_b with c_n = (i_n / (I_max K) − X cos β) / sin β,
///   and |w|² = 1 − X² leaves one equation f(X) = 0: a quadratic while unshaded (the paper's),
///   found on a grid and refined by bisection where K < 1. Every root that keeps the other two
///   faces dark is a candidate; the pick is the one nearest the boresight.
/// - 1 lit face: the directions that fit form an arc, symmetric about the plane of the face's
///   normal; the pick is its middle, on the face's azimuth with K(α) cos(α − β) = i / I_max
///   (the paper's β + arccos i, with the shading), and the arc's two ends are the candidates.
/// When that answer misses the readings by more than the consistency tolerance (ModelResidual:
/// a face lit by noise above the dark threshold, low currents near the horizon where noise
/// swamps their ratios), the estimator searches the field of view for the direction that
/// misses them least: a grid (rings every α_M/12 out to α_M, then every 0.1 of K, 24
/// azimuths), a local minimax search (sequential linear programming) to 1 mrad from its four
/// best separate points, the boresight and the closed form's answer, and on to 1e-10 rad from
/// the best of them. A fit within the tolerance is the answer (unique, one candidate); none
/// is the status kInconsistent, with the best fit's residual. Never NaN. The search costs
/// some tens of µs; readings the closed form fits within the tolerance do not need it.
///
/// From three cells (Estimate(currents, face), face 0…3 excluded, its current unknown) the
/// same, with the excluded face free — lit or dark, it costs nothing (ModelResidual with it
/// excluded) — by the number of the three faces that are lit:
/// - 3: the same linear solve, unique;
/// - 2 adjacent: the two-face roots, every root that keeps the third face dark a candidate
///   (one that lights the excluded face included, so the mirror fits also occur below α_gr);
/// - 2 opposite (the excluded face and the third one adjacent to both): K X and K (Y, Z)
///   along the pair fix X and that component; the component across is ±, the root(s)
///   keeping the third face dark the candidates;
/// - 1: an arc of fits, as for one lit face, which on the excluded face's side runs on past
///   where that face lights; found by walking around the lit face's normal; the pick is its
///   middle, the candidates its ends;
/// - 0: kNoSun (the Sun may be in front of the excluded face alone).
/// The search, when needed, fits the three; its answer is its best fit, and `unique` and
/// `spread_rad` are then the closed form's.

#include <string_view>
#include <string_view>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

class ModelEstimator final : public SunEstimator {
 public:
  /// `consistency_tolerance` [× I_max]: the largest ModelResidual of a reading that fits
  /// (> 0; for the sensor's noise, quantisation and calibration errors; see
  /// docs/estimators.md). `tolerance` [× I_max]: how far a dark face may be from its cut-off
  /// for a two-face root to count as a candidate; it decides which candidates are kept, not
  /// where they are.
  explicit ModelEstimator(const sensor::PyramidSensor& sensor,
                          double consistency_tolerance = kDefaultConsistencyTolerance,
                          double tolerance = 1e-9);
  using SunEstimator::Estimate;
  SunEstimate Estimate(const sensor::Currents& currents) const override;
  std::string_view name() const override { return "model"; }
  double consistency_tolerance() const { return consistency_tolerance_; }

 protected:
  SunEstimate EstimateThreeCells(const sensor::Currents& currents,
                                 int excluded_face) const override;

 private:
  // Three cells, face `x` excluded: the closed forms by the number of the other faces lit.
  void TwoFacesWithout(const std::array<double, 4>& g, int a, int b, int x, SunEstimate* e) const;
  void OppositeFacesWithout(const std::array<double, 4>& g, int a, int b, int x,
                            SunEstimate* e) const;
  void OneFaceWithout(const std::array<double, 4>& g, int a, int x, SunEstimate* e) const;
  // On the level curve K(α) n_a·s = g of one lit face `a` around its normal, at angle `psi`
  // from the face's azimuth plane (ψ = 0: away from the boresight): the direction into *s,
  // and whether it fits, i.e. is in view with every face but `a` and `x` dark.
  bool ArcPoint(int a, double g, int x, double psi, Eigen::Vector3d* s) const;
  // Face n dark at `s`, within `tolerance_` (in current, through K) of its cut-off.
  bool FaceDark(const Eigen::Vector3d& s, int n) const;
  void ClosedForm(const LitReadings& readings, SunEstimate* e) const;
  void TwoFaces(const std::array<double, 4>& g, int a, int b, SunEstimate* e) const;
  void OneFace(const std::array<double, 4>& g, int a, SunEstimate* e) const;
  // A direction of the search with its residual and, to tell apart directions of equal
  // residual, the sum of the four faces' residuals.
  struct Fit {
    Eigen::Vector3d s = Eigen::Vector3d::UnitX();
    double max = 0.0;
    double sum = 0.0;
    bool Better(const Fit& o) const { return max < o.max || (max == o.max && sum < o.sum); }
  };
  // `excluded`: a face that costs nothing (three cells), or -1.
  Fit Evaluate(const sensor::Currents& currents, const Eigen::Vector3d& s, int excluded) const;
  // The local search: from `start`, with the trust radius *radius_io [rad], until it is
  // below `last_radius` or after `iterations`.
  Fit Refine(const sensor::Currents& currents, Fit start, double* radius_io, double last_radius,
             int iterations, int excluded) const;
  void Search(const sensor::Currents& currents, SunEstimate* e, int excluded) const;
  // The search's starts: the closed form's answer, the boresight and the best separate grid
  // points; returns how many.
  static constexpr int kSearchStarts = 6;
  int SearchStarts(const sensor::Currents& currents, const Eigen::Vector3d& closed_form,
                   std::array<Fit, kSearchStarts>* starts, int excluded) const;
  // Two lit faces: the roots in X = cos α of their equations on the unit sphere (returns how
  // many), and the grid point nearest a fit for when there is none.
  int TwoFaceRoots(double ga, double gb, std::array<double, 6>* roots, double* best_x) const;
  // One lit face with reading g: X at the middle of the arc of fits, and at its ends.
  double OneFaceMiddle(double g) const;
  double OneFaceArcEnd(double g, double x0) const;
  Eigen::Vector3d FromAzimuthPlane(int face, double x, double along, double across) const;

  static constexpr int kUnshadedRings = 12, kShadedRings = 10, kAzimuths = 24;
  static constexpr std::size_t kGridPoints = (kUnshadedRings + kShadedRings) * kAzimuths;

  sensor::PyramidSensor sensor_;
  double consistency_tolerance_;
  double tolerance_;
  std::array<Eigen::Vector3d, kGridPoints> grid_;  // the search's starting grid, unit in S
  std::array<Eigen::Vector2d, 4> u_;               // azimuth direction (Y, Z) of each face's normal
};

}  // namespace heliotrope::estimation

#pragma once
/// The paper's sun-direction recovery (docs/specification.md §3), by the number of lit faces.
///
/// It works on the normalised currents of eq. (5), i_n / I_max, and ignores the baffle
/// shading K and the ε_PR cut-off, as the paper does:
/// - 4 lit: least squares on all four equations of (5), in closed form
///   X = Σi / (4 cos β), Z = (i1 − i2) / (2 sin β), Y = (i3 − i4) / (2 sin β);
/// - 3 lit: the three equations of the lit faces solved exactly;
/// - 2 lit: the two equations and |s| = 1, a line through the unit sphere; of its two
///   points (mirror images through the plane of the two normals) the one nearer the
///   boresight (larger X) is taken, which is exact for α ≤ α_gr;
/// - 1 lit: the azimuth of the lit face's normal and α = min(90°, β + arccos(i / I_max)),
///   the root consistent with both neighbouring faces dark (the paper gives no method);
/// and the result is normalised, which makes the 3- and 4-face cases exact under shading.
/// With a face excluded (Estimate(currents, face), Reading::excluded_face) the same rule runs
/// on the three other faces, the excluded one neither lit nor read: three lit give the exact
/// direction, two the two-face line, one the one-face rule (docs/estimators.md).
/// The status is never kInconsistent (and `residual` is left 0): the paper's answer is not a
/// fit of the full model, so its miss (ModelResidual at it) says nothing about whether some
/// direction fits.
///
/// PaperRule holds the other readings of the paper's text that the readings study
/// (heliotrope/study/paper_readings.h) measures; the default rule is the one above, the
/// registry's "paper".

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

/// Which of the two points of the two-face line on the unit sphere is taken.
enum class TwoFaceRoot {
  kNearBoresight,     ///< the larger X: exact for α ≤ α_gr (the default)
  kFarFromBoresight,  ///< the smaller X: exact where the Sun is past the plane of the two
                      ///< lit normals and unshaded (α_gr < α ≤ α_M on the diagonal azimuths)
  /// "A root chosen by continuity": the one nearer the run's previous estimate (Update with
  /// a previous estimate in the state); the near-boresight root when there is none (Estimate,
  /// or the first reading of a run). Where the Sun crosses the plane of the normals the two
  /// roots meet and the mirror branch is the nearer one, so this follows the true branch only
  /// from where it was already on it (a reading of three or four faces there).
  kNearestPrevious,
  /// The root that agrees with the whole reading: in view (X > 0) with the two other faces
  /// dark (n·s ≤ cos ε_PR) where the other root is not; the near-boresight root when both or
  /// neither agree.
  kConsistentWithDarkFaces,
};

struct PaperRule {
  TwoFaceRoot root = TwoFaceRoot::kNearBoresight;  ///< which of the two 2-face roots
  /// Divide the readings by K(α of the estimate) and recover again, repeated until the
  /// estimate moves by less than 1e-12 (at most kMaxShadingIterations times); readings
  /// above 1 after the division count as 1. Where that does not settle (the far root's fixed
  /// point repels: the iteration cycles), the fixed point K = K(α of the estimate from g / K)
  /// is found by bisection on K. Changes only the one- and two-face answers (the three- and
  /// four-face ones are normalised, so scale-free) and only estimates above α_M.
  bool invert_shading = false;
};

class PaperEstimator final : public SunEstimator {
 public:
  /// The most recoveries invert_shading makes after the first.
  static constexpr int kMaxShadingIterations = 50;

  explicit PaperEstimator(const sensor::PyramidSensor& sensor, PaperRule rule = {});

  using SunEstimator::Estimate;
  SunEstimate Estimate(const sensor::Currents& currents) const override;
  /// kNearestPrevious: the two-face root nearer state->sun_S when state->valid; the state then
  /// holds this answer (valid while the currents are good; a bad or dark reading clears it,
  /// and each new start counts in `resets`). The other rules: Estimate, state untouched.
  SunEstimate Update(const Reading& reading, EstimatorState* state) const override;
  std::string_view name() const override { return "paper"; }
  const PaperRule& rule() const { return rule_; }

 private:
  // Two lit faces a < b: the line {s : n_a·s = i_a, n_b·s = i_b} is p + t·d, with
  // p = λ_a n_a + λ_b n_b, λ = G⁻¹ (i_a, i_b), G the Gram matrix of the two normals, and
  // d = (n_a × n_b) / |n_a × n_b|.
  struct FacePair {
    Eigen::Matrix2d gram_inverse;
    Eigen::Vector3d direction;  // unit, with X ≥ 0 (so +t is the root nearer the boresight)
  };
  static int PairIndex(int a, int b);

  // The estimate from readings `g` (≤ 1) of the lit faces `r`, K ignored; `previous` (unit, or
  // null) decides kNearestPrevious's root. Not normalised.
  Eigen::Vector3d Solve(const LitReadings& r, const std::array<double, 4>& g,
                        const Eigen::Vector3d* previous) const;
  Eigen::Vector3d TwoFaces(int a, int b, const std::array<double, 4>& g,
                           const Eigen::Vector3d* previous) const;
  Eigen::Vector3d OneFace(int n, double g) const;
  // Solve with the readings divided by `shading` (> 0), clamped to 1. Unit.
  Eigen::Vector3d SolveUnshaded(const LitReadings& r, double shading,
                                const Eigen::Vector3d* previous) const;
  // The fixed point of the shading inversion by bisection on K, when iterating does not settle.
  Eigen::Vector3d BisectShading(const LitReadings& r, const Eigen::Vector3d* previous) const;
  // Solve, then the shading inversion when the rule asks for it. Unit.
  Eigen::Vector3d Recover(const LitReadings& r, const Eigen::Vector3d* previous) const;
  SunEstimate EstimateFrom(const sensor::Currents& currents, const Eigen::Vector3d* previous,
                           int excluded_face) const;
  SunEstimate EstimateThreeCells(const sensor::Currents& currents,
                                 int excluded_face) const override;

  sensor::PyramidSensor sensor_;
  PaperRule rule_;
  std::array<Eigen::Matrix3d, 4> inverse_without_;  // rows: normals of the lit faces, in order
  std::array<FacePair, 6> pairs_;
  std::array<double, 4> face_cos_phi_;  // cos of the azimuth of each face normal
  std::array<double, 4> face_sin_phi_;  // sin of the azimuth of each face normal
};

}  // namespace heliotrope::estimation

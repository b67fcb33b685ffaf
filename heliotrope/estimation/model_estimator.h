#pragma once
/// The model-inverting snapshot estimator (SPEC §3, "beyond the paper"): it uses what the
/// sensor model knows — the shading K(α), the ε_PR cut-off and the faces that read zero —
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
/// A reading no direction fits exactly (noise) still gets the nearest fit, never NaN.

#include <string_view>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

class ModelEstimator final : public SunEstimator {
 public:
  /// `tolerance` [× I_max]: how far a reading may be from the model and still fit (for
  /// noise and quantisation); it decides which candidates are kept, not where they are.
  explicit ModelEstimator(const sensor::PyramidSensor& sensor, double tolerance = 1e-9);
  SunEstimate Estimate(const sensor::Currents& currents) const override;
  std::string_view name() const override { return "model"; }

 private:
  void TwoFaces(const std::array<double, 4>& g, int a, int b, SunEstimate* e) const;
  void OneFace(const std::array<double, 4>& g, int a, SunEstimate* e) const;
  Eigen::Vector3d FromAzimuthPlane(int face, double x, double along, double across) const;

  sensor::PyramidSensor sensor_;
  double tolerance_;
  std::array<Eigen::Vector2d, 4> u_;  // azimuth direction (Y, Z) of each face's normal
};

}  // namespace heliotrope::estimation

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
/// The status is never kInconsistent (and `residual` is left 0): the paper's answer is not a
/// fit of the full model, so its miss (ModelResidual at it) says nothing about whether some
/// direction fits.

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

class PaperEstimator final : public SunEstimator {
 public:
  explicit PaperEstimator(const sensor::PyramidSensor& sensor);

  SunEstimate Estimate(const sensor::Currents& currents) const override;
  std::string_view name() const override { return "paper"; }

 private:
  // Two lit faces a < b: the line {s : n_a·s = i_a, n_b·s = i_b} is p + t·d, with
  // p = λ_a n_a + λ_b n_b, λ = G⁻¹ (i_a, i_b), G the Gram matrix of the two normals, and
  // d = (n_a × n_b) / |n_a × n_b|.
  struct FacePair {
    Eigen::Matrix2d gram_inverse;
    Eigen::Vector3d direction;  // unit, with X ≥ 0 (so +t is the root nearer the boresight)
  };
  static int PairIndex(int a, int b);

  sensor::PyramidSensor sensor_;
  std::array<Eigen::Matrix3d, 4> inverse_without_;  // rows: normals of the lit faces, in order
  std::array<FacePair, 6> pairs_;
  std::array<double, 4> face_cos_phi_;  // cos of the azimuth of each face normal
  std::array<double, 4> face_sin_phi_;  // sin of the azimuth of each face normal
};

}  // namespace heliotrope::estimation

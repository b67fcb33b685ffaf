#include "heliotrope/estimation/paper_estimator.h"

#include <algorithm>
#include <cmath>

#include "heliotrope/math/angles.h"

namespace heliotrope::estimation {

int PaperEstimator::PairIndex(int a, int b) {
  // (0,1) (0,2) (0,3) (1,2) (1,3) (2,3) → 0…5, for a < b.
  static constexpr int kIndex[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
  return kIndex[a][b];
}

PaperEstimator::PaperEstimator(const sensor::PyramidSensor& sensor) : sensor_(sensor) {
  const auto& normals = sensor_.normals();
  for (int dark = 0; dark < 4; ++dark) {
    Eigen::Matrix3d rows;
    int r = 0;
    for (int n = 0; n < 4; ++n) {
      if (n != dark) rows.row(r++) = normals[n].transpose();
    }
    inverse_without_[dark] = rows.inverse();
  }
  for (int a = 0; a < 4; ++a) {
    for (int b = a + 1; b < 4; ++b) {
      FacePair& pair = pairs_[PairIndex(a, b)];
      const double c = normals[a].dot(normals[b]);
      Eigen::Matrix2d gram;
      gram << 1.0, c, c, 1.0;
      pair.gram_inverse = gram.inverse();
      Eigen::Vector3d d = normals[a].cross(normals[b]).normalized();
      pair.direction = d.x() < 0.0 ? Eigen::Vector3d(-d) : d;
    }
  }
  // Faces 1…4 face +Z, −Z, +Y, −Y: azimuths 90°, 270°, 0°, 180°, given by their cosines and
  // sines exactly.
  face_cos_phi_ = {0.0, 0.0, 1.0, -1.0};
  face_sin_phi_ = {1.0, -1.0, 0.0, 0.0};
}

SunEstimate PaperEstimator::Estimate(const sensor::Currents& currents) const {
  SunEstimate estimate;
  LitReadings r;
  if (!ReadCurrents(currents, sensor_.params().i_max, &estimate, &r)) return estimate;
  const std::array<double, 4>& i = r.g;
  const std::array<int, 4>& lit_faces = r.faces;

  const auto& normals = sensor_.normals();
  Eigen::Vector3d sun;
  switch (r.count) {
    case 4:
      sun = FourFaceLeastSquares(sensor_, i);
      break;
    case 3: {
      int dark = 0;
      while (i[dark] > 0.0) ++dark;
      sun = inverse_without_[dark] *
            Eigen::Vector3d(i[lit_faces[0]], i[lit_faces[1]], i[lit_faces[2]]);
      break;
    }
    case 2: {
      const int a = lit_faces[0];
      const int b = lit_faces[1];
      const FacePair& pair = pairs_[PairIndex(a, b)];
      const Eigen::Vector2d lambda = pair.gram_inverse * Eigen::Vector2d(i[a], i[b]);
      const Eigen::Vector3d p = lambda[0] * normals[a] + lambda[1] * normals[b];
      // The line meets the sphere where t² = 1 − |p|²; a negative value (currents that no
      // direction gives, or rounding at α_gr) leaves the nearest point, p itself.
      const double t = std::sqrt(std::max(0.0, 1.0 - p.squaredNorm()));
      sun = p + t * pair.direction;
      break;
    }
    default: {  // 1 lit
      // α = min(90°, β + arccos i) without trigonometry: cos(β + arccos i) =
      // i cos β − √(1 − i²) sin β and sin(β + arccos i) = i sin β + √(1 − i²) cos β;
      // a non-positive cosine means β + arccos i ≥ 90°, where α is clamped to 90°.
      const int n = lit_faces[0];
      const double root = std::sqrt((1.0 - i[n]) * (1.0 + i[n]));
      const double cos_alpha = i[n] * sensor_.cos_beta() - root * sensor_.sin_beta();
      const double sin_alpha =
          cos_alpha > 0.0 ? i[n] * sensor_.sin_beta() + root * sensor_.cos_beta() : 1.0;
      sun = {std::max(cos_alpha, 0.0), sin_alpha * face_cos_phi_[n], sin_alpha * face_sin_phi_[n]};
      break;
    }
  }
  estimate.sun_S = UnitOrBoresight(sun);
  return estimate;
}

}  // namespace heliotrope::estimation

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

PaperEstimator::PaperEstimator(const sensor::PyramidSensor& sensor, PaperRule rule)
    : sensor_(sensor), rule_(rule) {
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

Eigen::Vector3d PaperEstimator::TwoFaces(int a, int b, const std::array<double, 4>& g,
                                         const Eigen::Vector3d* previous) const {
  const auto& normals = sensor_.normals();
  const FacePair& pair = pairs_[PairIndex(a, b)];
  const Eigen::Vector2d lambda = pair.gram_inverse * Eigen::Vector2d(g[a], g[b]);
  const Eigen::Vector3d p = lambda[0] * normals[a] + lambda[1] * normals[b];
  // The line meets the sphere where t² = 1 − |p|²; a negative value (currents that no
  // direction gives, or rounding at α_gr) leaves the nearest point, p itself.
  const double t = std::sqrt(std::max(0.0, 1.0 - p.squaredNorm()));
  const Eigen::Vector3d near = p + t * pair.direction;
  const Eigen::Vector3d far = p - t * pair.direction;
  switch (rule_.root) {
    case TwoFaceRoot::kFarFromBoresight:
      return far;
    case TwoFaceRoot::kNearestPrevious:
      // A tie (the roots meet) keeps the near one.
      if (previous != nullptr && (far - *previous).squaredNorm() < (near - *previous).squaredNorm())
        return far;
      return near;
    case TwoFaceRoot::kConsistentWithDarkFaces: {
      const auto agrees = [&](const Eigen::Vector3d& s) {
        bool dark = s.x() > 0.0;
        for (int n = 0; n < 4; ++n) {
          if (n != a && n != b) dark = dark && normals[n].dot(s) <= sensor_.cos_eps_pr() * s.norm();
        }
        return dark;
      };
      return agrees(far) && !agrees(near) ? far : near;
    }
    case TwoFaceRoot::kNearBoresight:
      break;
  }
  return near;
}

Eigen::Vector3d PaperEstimator::OneFace(int n, double g) const {
  // α = min(90°, β + arccos g) without trigonometry: cos(β + arccos g) =
  // g cos β − √(1 − g²) sin β and sin(β + arccos g) = g sin β + √(1 − g²) cos β;
  // a non-positive cosine means β + arccos g ≥ 90°, where α is clamped to 90°.
  const double root = std::sqrt((1.0 - g) * (1.0 + g));
  const double cos_alpha = g * sensor_.cos_beta() - root * sensor_.sin_beta();
  const double sin_alpha =
      cos_alpha > 0.0 ? g * sensor_.sin_beta() + root * sensor_.cos_beta() : 1.0;
  return {std::max(cos_alpha, 0.0), sin_alpha * face_cos_phi_[n], sin_alpha * face_sin_phi_[n]};
}

Eigen::Vector3d PaperEstimator::Solve(const LitReadings& r, const std::array<double, 4>& g,
                                      const Eigen::Vector3d* previous) const {
  switch (r.count) {
    case 4:
      return FourFaceLeastSquares(sensor_, g);
    case 3: {
      int dark = 0;
      while (r.g[dark] > 0.0) ++dark;
      return inverse_without_[dark] * Eigen::Vector3d(g[r.faces[0]], g[r.faces[1]], g[r.faces[2]]);
    }
    case 2:
      return TwoFaces(r.faces[0], r.faces[1], g, previous);
    default:  // 1 lit
      return OneFace(r.faces[0], g[r.faces[0]]);
  }
}

Eigen::Vector3d PaperEstimator::SolveUnshaded(const LitReadings& r, double shading,
                                              const Eigen::Vector3d* previous) const {
  std::array<double, 4> g{};
  for (int n = 0; n < 4; ++n) g[n] = std::min(1.0, r.g[n] / shading);
  return UnitOrBoresight(Solve(r, g, previous));
}

Eigen::Vector3d PaperEstimator::BisectShading(const LitReadings& r,
                                              const Eigen::Vector3d* previous) const {
  // F(K) = K(α of SolveUnshaded(K)) − K is < 0 at K = 1 (the caller's case) and continuous for
  // a fixed root rule. A K where F ≥ 0: halve K from 1 (small K drives the readings to 1, where
  // the two-face line misses the sphere and the estimate lies at the plane of the normals,
  // typically unshaded). Then bisect to the K where F changes sign.
  const auto f = [&](double k) {
    return sensor_.IlluminationFromCosAlpha(SolveUnshaded(r, k, previous).x()) - k;
  };
  double high = 1.0;  // F(high) < 0
  double low = 0.5;
  while (f(low) < 0.0) {
    high = low;
    low *= 0.5;
    if (low < 1e-12) return SolveUnshaded(r, high, previous);  // no sign change found
  }
  for (int k = 0; k < 64 && high - low > 1e-15; ++k) {
    const double mid = 0.5 * (low + high);
    (f(mid) < 0.0 ? high : low) = mid;
  }
  return SolveUnshaded(r, low, previous);
}

Eigen::Vector3d PaperEstimator::Recover(const LitReadings& r,
                                        const Eigen::Vector3d* previous) const {
  Eigen::Vector3d sun = UnitOrBoresight(Solve(r, r.g, previous));
  if (!rule_.invert_shading || sensor_.IlluminationFromCosAlpha(sun.x()) == 1.0) return sun;
  // The fixed point of s = Solve(g / K(s)). K = 0 (an estimate at α ≥ 90°) cannot be divided
  // by: it counts as the smallest K, all readings clamped to 1.
  for (int k = 0; k < kMaxShadingIterations; ++k) {
    const double shading = std::max(sensor_.IlluminationFromCosAlpha(sun.x()), 1e-300);
    const Eigen::Vector3d next = SolveUnshaded(r, shading, previous);
    const bool settled = (next - sun).norm() < 1e-12;
    sun = next;
    if (settled) return sun;
  }
  // Not settled: the fixed point repels (the far root's α swings more than K changes, and the
  // iteration falls into a cycle); find it by bisection on K instead.
  return BisectShading(r, previous);
}

SunEstimate PaperEstimator::EstimateFrom(const sensor::Currents& currents,
                                         const Eigen::Vector3d* previous,
                                         int excluded_face) const {
  SunEstimate estimate;
  LitReadings r;
  // Four cells (-1, a constant in Estimate): ReadCurrents itself, the four-cell path as it was.
  const bool good =
      NamesFace(excluded_face)
          ? ReadCurrentsExcluding(currents, sensor_.params().i_max, excluded_face, &estimate, &r)
          : ReadCurrents(currents, sensor_.params().i_max, &estimate, &r);
  if (!good) return estimate;
  estimate.sun_S = Recover(r, previous);
  return estimate;
}

SunEstimate PaperEstimator::Estimate(const sensor::Currents& currents) const {
  return EstimateFrom(currents, nullptr, -1);
}

SunEstimate PaperEstimator::EstimateThreeCells(const sensor::Currents& currents,
                                               int excluded_face) const {
  return EstimateFrom(currents, nullptr, excluded_face);
}

SunEstimate PaperEstimator::Update(const Reading& reading, EstimatorState* state) const {
  if (rule_.root != TwoFaceRoot::kNearestPrevious)
    return Estimate(reading.currents, reading.excluded_face);
  const SunEstimate estimate = EstimateFrom(reading.currents, state->valid ? &state->sun_S : nullptr,
                                            reading.excluded_face);
  if (!estimate.ok()) {
    state->valid = false;  // the Sun is lost: the next estimate starts afresh
    return estimate;
  }
  if (!state->valid) ++state->resets;
  state->valid = true;
  state->sun_S = estimate.sun_S;
  return estimate;
}

}  // namespace heliotrope::estimation

#include "heliotrope/estimation/wls_estimator.h"

#include <Eigen/Cholesky>
#include <array>

namespace heliotrope::estimation {

SunEstimate WlsEstimator::Estimate(const sensor::Currents& currents) const {
  SunEstimate e;
  LitReadings r;
  if (!ReadCurrents(currents, sensor_.params().i_max, &e, &r)) return e;
  Solve(r, &e);
  return e;
}

SunEstimate WlsEstimator::EstimateThreeCells(const sensor::Currents& currents,
                                             int excluded_face) const {
  SunEstimate e;
  LitReadings r;
  if (!ReadCurrentsExcluding(currents, sensor_.params().i_max, excluded_face, &e, &r)) return e;
  Solve(r, &e);
  return e;
}

void WlsEstimator::Solve(const LitReadings& r, SunEstimate* out) const {
  SunEstimate& e = *out;
  const std::array<double, 4>& g = r.g;
  const std::array<int, 4>& lit = r.faces;
  const auto& normals = sensor_.normals();
  Eigen::Vector3d v;
  if (e.lit >= 3) {
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int k = 0; k < e.lit; ++k) {
      const double w = g[static_cast<std::size_t>(lit[static_cast<std::size_t>(k)])];
      const Eigen::Vector3d& nn =
          normals[static_cast<std::size_t>(lit[static_cast<std::size_t>(k)])];
      normal += w * nn * nn.transpose();
      rhs += w * w * nn;
    }
    v = normal.ldlt().solve(rhs);
  } else if (e.lit == 2) {
    // Rank two: the minimum-norm solution v = Nᵀ (N Nᵀ)⁻¹ g, in the plane of the two normals
    // (the weights drop out of an exactly determined system).
    const Eigen::Vector3d& na = normals[static_cast<std::size_t>(lit[0])];
    const Eigen::Vector3d& nb = normals[static_cast<std::size_t>(lit[1])];
    const double c = na.dot(nb);
    const double ga = g[static_cast<std::size_t>(lit[0])], gb = g[static_cast<std::size_t>(lit[1])];
    v = ((ga - c * gb) * na + (gb - c * ga) * nb) / (1.0 - c * c);
  } else {
    v = normals[static_cast<std::size_t>(lit[0])];
  }
  e.sun_S = UnitOrBoresight(v);
}

}  // namespace heliotrope::estimation

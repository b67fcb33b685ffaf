#pragma once
/// The classical coarse-sun-sensor estimate, as a baseline (docs/specification.md §3, "beyond the paper"):
/// weighted least squares of n_n · v = i_n / I_max over the lit faces, weights w_n = i_n / I_max
/// (a bright face's reading is the more reliable), normalised. With two lit faces the normal
/// matrix is singular and the minimum-norm solution lies in the plane of the two normals;
/// with one it is the face normal: the usual "sum of lit normals" behaviour of such sensors.
/// With a face excluded the same runs on the three other faces' readings (three lit: the
/// exact direction, as least squares of three equations in three unknowns).
/// Like the paper's, it never gives the status kInconsistent (and leaves `residual` 0): it does
/// not fit the full model.

#include <string_view>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

class WlsEstimator final : public SunEstimator {
 public:
  explicit WlsEstimator(const sensor::PyramidSensor& sensor) : sensor_(sensor) {}
  using SunEstimator::Estimate;
  SunEstimate Estimate(const sensor::Currents& currents) const override;
  std::string_view name() const override { return "wls"; }

 private:
  SunEstimate EstimateThreeCells(const sensor::Currents& currents,
                                 int excluded_face) const override;
  // The estimate from the good readings `r`; `e` holds their status and lit count.
  void Solve(const LitReadings& r, SunEstimate* e) const;

  sensor::PyramidSensor sensor_;
};

}  // namespace heliotrope::estimation

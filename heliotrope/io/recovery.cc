#include "heliotrope/io/recovery.h"

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::io {

Recoverer::Recoverer(const Config& config)
    : sensor_(config.sensor),
      tolerance_(campaign::DispersedConsistencyTolerance(config.scenario.consistency_tolerance,
                                                         config.dispersion)),
      estimator_(estimation::MakeEstimator(config.estimator_name, sensor_, tolerance_)) {}

Recovery Recoverer::Recover(const sensor::Currents& currents) const {
  Recovery r{estimator_->Estimate(currents), 0.0, false};
  const bool inconsistent = r.estimate.status == estimation::EstimateStatus::kInconsistent;
  // How well the answer fits (the estimators that fit the model know; for the others it is
  // computed here): the best fit's miss when inconsistent, nothing for the other statuses.
  r.residual = r.estimate.ok() ? estimation::ModelResidual(sensor_, currents, r.estimate.sun_S)
                               : r.estimate.residual;
  r.bad_input =
      !r.estimate.ok() && r.estimate.status != estimation::EstimateStatus::kNoSun && !inconsistent;
  return r;
}

std::string Recoverer::Reason(const Recovery& recovery, const sensor::Currents& currents) const {
  return estimation::DescribeStatus(recovery.estimate, currents, sensor_.params().i_max,
                                    tolerance_);
}

namespace {

Json Vector(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace

Json RecoveryJson(const Recovery& r, const std::string& reason) {
  const estimation::SunEstimate& e = r.estimate;
  if (!e.ok()) {
    const bool inconsistent = e.status == estimation::EstimateStatus::kInconsistent;
    return {{"sun_s", nullptr},
            {"alpha_deg", nullptr},
            {"phi_deg", nullptr},
            {"lit", e.lit},
            {"status", std::string(estimation::StatusName(e.status))},
            {"residual", inconsistent ? Json(r.residual) : Json(nullptr)},
            {"reason", reason}};
  }
  Json json = {{"sun_s", Vector(e.sun_S)},
               {"alpha_deg", RadToDeg(e.alpha())},
               {"phi_deg", RadToDeg(e.phi())},
               {"lit", e.lit},
               {"status", "ok"},
               {"residual", r.residual}};
  if (e.n_candidates > 0) {  // estimators that know the other fits add them (not the paper's)
    json["unique"] = e.unique;
    json["spread_deg"] = RadToDeg(e.spread_rad);
    Json& list = json["candidates"] = Json::array();
    for (int k = 0; k < e.n_candidates; ++k)
      list.push_back(Vector(e.candidates[static_cast<std::size_t>(k)]));
    if (e.arc) json["arc_length_deg"] = RadToDeg(e.arc_length_rad);
  }
  return json;
}

}  // namespace heliotrope::io

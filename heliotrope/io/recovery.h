#pragma once
/// The Sun direction from four currents as `heliotrope recover` gives it, and as the Python
/// module's recover gives it for each row: the configured estimator, judged by the tolerance
/// the campaign's sensor errors need, with what is said of the answer (docs/estimators.md).

#include <memory>
#include <string>
#include <string_view>

#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/io/config.h"
#include "heliotrope/io/json.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::io {

/// An estimate of four currents, with what is said about it.
struct Recovery {
  estimation::SunEstimate estimate;
  /// [× I_max] how far the model is from the currents: at the answer when ok, the best fit's
  /// miss when inconsistent, 0 for the other statuses
  double residual = 0.0;
  /// readings no sensor gives (not "no Sun", not "inconsistent"): the CLI refuses them
  bool bad_input = false;
};

/// The configured sensor and estimator (`config.estimator_name`), made once for any number
/// of readings. Readings come from a real sensor, so they are judged by the consistency
/// tolerance its specified errors need (campaign::DispersedConsistencyTolerance), not the
/// ideal sensor's. Recover is const and allocation-free: share one across threads.
class Recoverer {
 public:
  explicit Recoverer(const Config& config);
  Recovery Recover(const sensor::Currents& currents) const;
  /// Why the estimate is what it is, in words (estimation::DescribeStatus).
  std::string Reason(const Recovery& recovery, const sensor::Currents& currents) const;
  std::string_view estimator_name() const { return estimator_->name(); }

 private:
  sensor::PyramidSensor sensor_;
  double tolerance_;
  std::unique_ptr<estimation::SunEstimator> estimator_;
};

/// `recover --json`'s object: sun_s, alpha_deg, phi_deg, lit, status, residual, and for an
/// answer that is not ok its reason; for the estimators that list the other fits, unique,
/// spread_deg, candidates and (on an arc) arc_length_deg. `reason` is Recoverer::Reason.
Json RecoveryJson(const Recovery& recovery, const std::string& reason);

}  // namespace heliotrope::io

#include "heliotrope/estimation/tracking_estimator.h"

#include <fmt/format.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"

#include "heliotrope/math/angles.h"

namespace heliotrope::estimation {

TrackingEstimator::TrackingEstimator(const sensor::PyramidSensor& sensor,
                                     double consistency_tolerance, double reset_angle_rad,
                                     double tolerance, double coast_max_s)
    : sensor_(sensor),
      model_(sensor, consistency_tolerance, tolerance),
      reset_angle_(reset_angle_rad),
      cos_alpha_gr_(std::cos(sensor::AlphaGr(sensor.params().beta))),
      coast_max_s_(coast_max_s) {
  if (!(coast_max_s > 0.0) || !std::isfinite(coast_max_s)) {
    throw ParameterError("coast_max_s", fmt::format("{}", coast_max_s), "a finite time > 0 s");
  }
}

SunEstimate TrackingEstimator::Estimate(const sensor::Currents& currents) const {
  return model_.Estimate(currents);
}

SunEstimate TrackingEstimator::EstimateThreeCells(const sensor::Currents& currents,
                                                  int excluded_face) const {
  return model_.Estimate(currents, excluded_face);
}

Eigen::Vector3d TrackingEstimator::OntoArc(const Eigen::Vector3d& p, int face, double g) const {
  const Eigen::Vector3d& n = sensor_.normals()[static_cast<std::size_t>(face)];
  Eigen::Vector3d s = p;
  for (int k = 0; k < 4; ++k) {
    const double x = s.x();
    const double k0 = sensor_.IlluminationFromCosAlpha(x);
    const double dx = 1e-7;
    const double dk = (sensor_.IlluminationFromCosAlpha(std::min(1.0, x + dx)) -
                       sensor_.IlluminationFromCosAlpha(std::max(0.0, x - dx))) /
                      (std::min(1.0, x + dx) - std::max(0.0, x - dx));
    const double h = k0 * n.dot(s) - g;
    const Eigen::Vector3d grad = k0 * n + n.dot(s) * dk * Eigen::Vector3d::UnitX();
    // Project the gradient onto the sphere's tangent plane, step, renormalise.
    const Eigen::Vector3d tangent = grad - grad.dot(s) * s;
    const double t2 = tangent.squaredNorm();
    if (!(t2 > 0.0)) break;
    s = UnitOrBoresight(s - (h / t2) * tangent);
  }
  return s;
}

// The snapshot's pick nearest the prediction `p`: on an arc of fits (one lit face) the
// prediction moved onto it when the neighbours stay dark, else the nearer arc end; among
// mirror candidates, the nearest; a unique fit as it is.
Eigen::Vector3d TrackingEstimator::Correct(const sensor::Currents& currents,
                                           const SunEstimate& snap,
                                           const Eigen::Vector3d& p, int excluded) const {
  if (snap.arc) {
    int face = 0;
    for (int n = 0; n < 4; ++n) {
      if (n != excluded && currents[n] > 0.0) face = n;
    }
    const Eigen::Vector3d on =
        OntoArc(p, face, std::min(currents[face] / sensor_.params().i_max, 1.0));
    const sensor::Currents check = sensor::MeasureCurrents(sensor_, on);
    bool fits = true;
    for (int n = 0; n < 4; ++n)
      fits = fits && (n == excluded || (check[n] > 0.0) == (currents[n] > 0.0));
    if (fits) return on;
    // The nearer arc end (of two; the later on a tie).
    int end = 0;
    for (int k = 1; k < snap.n_candidates; ++k) {
      if (AngleBetween(p, snap.candidates[static_cast<std::size_t>(k)]) <=
          AngleBetween(p, snap.candidates[static_cast<std::size_t>(end)]))
        end = k;
    }
    return snap.candidates[static_cast<std::size_t>(end)];
  }
  if (snap.unique) return snap.sun_S;
  int best = 0;
  for (int k = 1; k < snap.n_candidates; ++k) {
    if (AngleBetween(p, snap.candidates[static_cast<std::size_t>(k)]) <
        AngleBetween(p, snap.candidates[static_cast<std::size_t>(best)])) {
      best = k;
    }
  }
  return snap.candidates[static_cast<std::size_t>(best)];
}

namespace {

// The face a reading leaves out, or -1.
int Excluded(const Reading& reading) {
  return NamesFace(reading.excluded_face) ? reading.excluded_face : -1;
}

// The Sun turns at −ω_S in S over the reading's interval.
Eigen::Vector3d Propagate(const Reading& reading, const Eigen::Vector3d& sun_S) {
  const Eigen::Vector3d& w_S = reading.w_S;
  const double angle = w_S.norm() * reading.dt_s;
  if (!(angle > 0.0)) return sun_S;
  return Eigen::AngleAxisd(-angle, w_S / w_S.norm()) * sun_S;
}

}  // namespace

// Whether `currents` are the model's at `p` dimmed by one common factor below 1 (a penumbra),
// within the consistency tolerance: the least-squares factor f = Σ i m / Σ m².
bool TrackingEstimator::DimmedAt(const sensor::Currents& currents, const Eigen::Vector3d& p,
                                 int excluded) const {
  const sensor::Currents m = sensor::MeasureCurrents(sensor_, p);
  double im = 0.0, mm = 0.0;
  for (int n = 0; n < 4; ++n) {
    if (n == excluded) continue;
    im += currents[n] * m[n];
    mm += m[n] * m[n];
  }
  if (!(mm > 0.0)) return false;
  const double f = im / mm;
  if (!(f < 1.0)) return false;
  const double limit = model_.consistency_tolerance() * sensor_.params().i_max;
  for (int n = 0; n < 4; ++n) {
    if (n != excluded && !(std::abs(currents[n] - f * m[n]) <= limit)) return false;
  }
  return true;
}

// Without a reading to use — no face lit, or a reading no direction fits that is the
// track's Sun dimmed (a penumbra) — the track propagated, when it says the Sun is where
// every face would be lit and the coast is not spent: the estimate becomes it, status
// kCoasting. Returns false when the track cannot coast.
bool TrackingEstimator::Coast(const Reading& reading, EstimatorState* state,
                              SunEstimate* snap) const {
  const bool dark = snap->status == EstimateStatus::kNoSun;
  if (!state->valid || (!dark && snap->status != EstimateStatus::kInconsistent)) return false;
  const Eigen::Vector3d p = UnitOrBoresight(Propagate(reading, state->sun_S));
  if (p.x() < cos_alpha_gr_ || state->coast_s >= coast_max_s_) return false;
  if (!dark && !DimmedAt(reading.currents, p, Excluded(reading))) return false;
  state->coast_s += reading.dt_s;
  state->sun_S = p;
  snap->status = EstimateStatus::kCoasting;
  snap->sun_S = p;
  return true;
}

SunEstimate TrackingEstimator::Update(const Reading& reading, EstimatorState* state) const {
  const sensor::Currents& currents = reading.currents;
  const int excluded = Excluded(reading);
  SunEstimate snap = model_.Estimate(currents, excluded);
  if (!snap.ok()) {
    if (Coast(reading, state, &snap)) return snap;
    state->valid = false;  // the Sun is lost: the next estimate restarts the track
    state->coast_s = 0.0;
    return snap;
  }
  state->coast_s = 0.0;
  if (!state->valid) {
    state->valid = true;
    ++state->resets;
    state->sun_S = snap.sun_S;
    return snap;
  }
  // Predict: the Sun turns at −ω_S in S.
  const Eigen::Vector3d p = Propagate(reading, state->sun_S);

  Eigen::Vector3d corrected = Correct(currents, snap, p, excluded);
  if (AngleBetween(p, corrected) > reset_angle_) {
    ++state->resets;
    corrected = snap.arc || !snap.unique ? snap.sun_S : corrected;
  }
  if (corrected != snap.sun_S) {
    const double residual = ModelResidual(sensor_, currents, corrected, excluded);
    if (residual <= model_.consistency_tolerance()) {
      snap.residual = residual;
    } else {
      corrected = snap.sun_S;
    }
  }
  state->sun_S = corrected;
  snap.sun_S = corrected;
  return snap;
}

}  // namespace heliotrope::estimation

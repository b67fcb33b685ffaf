#include "heliotrope/study/albedo_orbit.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/core/parallel.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/environment/albedo.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/environment/orbit.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/grid.h"

namespace heliotrope::study {
namespace {

using environment::AlbedoView;

double Largest(const sensor::Currents& c) { return *std::max_element(c.begin(), c.end()); }

// The Sun ψ from the zenith (−body), at the azimuth χ about it.
Eigen::Vector3d SunAbout(const Eigen::Vector3d& body, double psi, double chi) {
  const Eigen::Vector3d zenith = -body;
  const Eigen::Vector3d e1 = zenith.unitOrthogonal(), e2 = zenith.cross(e1);
  return std::cos(psi) * zenith + std::sin(psi) * (std::cos(chi) * e1 + std::sin(chi) * e2);
}

// The largest current on any face over the attitudes, for the Sun ψ from the zenith: a grid
// of the body's direction (polar angle from the boresight, azimuth over a quarter turn: a
// quarter turn about the boresight permutes the faces) and of the Sun's azimuth about it,
// then a finer grid around the best.
double WorstOverAttitudes(const sensor::PyramidSensor& sensor, double k, double albedo,
                          double psi) {
  double best = 0.0, best_a = 0.0, best_b = 0.0, best_c = 0.0;
  auto try_at = [&](double a, double b, double c) {
    const Eigen::Vector3d body = SunFromAngles(a, b);  // the body at α = a, φ = b in S
    const double current =
        Largest(environment::ReflectedCurrents(sensor, {body, SunAbout(body, psi, c), k}, albedo));
    if (current > best) best = current, best_a = a, best_b = b, best_c = c;
  };
  const double coarse = DegToRad(6.0), fine = DegToRad(1.5);
  for (double a = 0.0; a <= kPi + 1e-9; a += coarse) {
    for (double b = 0.0; b < kHalfPi - 1e-9; b += coarse) {
      for (double c = 0.0; c < kTwoPi - 1e-9; c += DegToRad(10.0)) try_at(a, b, c);
    }
  }
  const double a0 = best_a, b0 = best_b, c0 = best_c;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      for (int l = -6; l <= 6; ++l) try_at(a0 + i * fine, b0 + j * fine, c0 + l * fine);
    }
  }
  return best;
}

}  // namespace

AlbedoOrbitStudy StudyAlbedoOverOrbit(const sim::Scenario& scenario, double step_s,
                                      int threads) {
  CheckThreads(threads);
  const environment::Body central = environment::CentralBody(scenario.orbit);
  if (central == environment::Body::kNone) {
    throw ParameterError("orbit.central_body", "\"none\"",
                         "\"moon\" or \"earth\": the study needs an orbit");
  }
  environment::ValidateOrbitParams(scenario.orbit);
  if (scenario.orbit.eccentricity != 0.0) {
    throw ParameterError("orbit.eccentricity", fmt::format("{}", scenario.orbit.eccentricity),
                         "0: the study is for a circular orbit (one R/a)");
  }
  AlbedoOrbitStudy study;
  const double a_km = scenario.orbit.semi_major_axis_km;
  study.period_s = kTwoPi * std::sqrt(a_km * a_km * a_km / environment::BodyMuKm3S2(central));
  if (!std::isfinite(step_s) || !(step_s > 0.0) || step_s > study.period_s) {
    throw ParameterError("--step-s", fmt::format("{}", step_s),
                         fmt::format("a step in (0, {:.1f}] s, the orbit's period", study.period_s));
  }
  const double radius_km = environment::BodyRadiusKm(central);
  study.sin_angular_radius = radius_km / a_km;
  study.albedo = environment::AlbedoOf(scenario.albedo, central);
  study.threshold =
      scenario.albedo.fsw_dark_threshold > 0.0 ? scenario.albedo.fsw_dark_threshold : 0.08;
  const sensor::PyramidSensor sensor(scenario.sensor);
  const double i_max = sensor.params().i_max;
  const double tolerance = campaign::DispersedConsistencyTolerance(
      scenario.consistency_tolerance, campaign::DispersionParams{});
  std::vector<std::unique_ptr<estimation::SunEstimator>> estimators;
  for (const std::string_view name : estimation::EstimatorNames()) {
    if (name == "tracking") continue;  // it needs a history; its snapshot is "model"
    study.estimators.emplace_back(name);
    estimators.push_back(estimation::MakeEstimator(name, sensor, tolerance));
  }

  // The worst attitude depends on ψ (and R/d) alone: tabulated every 3° up to where the
  // visible disc is dark (90° + γ_m), linear between.
  const double gamma_m = std::acos(std::min(1.0, study.sin_angular_radius));
  const double psi_step = DegToRad(3.0);
  std::vector<double> worst_of_psi(
      static_cast<std::size_t>(std::floor((kHalfPi + gamma_m) / psi_step)) + 2);
  ParallelFor(static_cast<long>(worst_of_psi.size()), threads, [&](long i) {
    worst_of_psi[static_cast<std::size_t>(i)] = WorstOverAttitudes(
        sensor, study.sin_angular_radius, study.albedo, static_cast<double>(i) * psi_step);
  });
  auto worst_at = [&](double psi) {
    const double f = psi / psi_step;
    const std::size_t i = static_cast<std::size_t>(f);
    if (i + 1 >= worst_of_psi.size()) return worst_of_psi.back();
    return worst_of_psi[i] + (f - static_cast<double>(i)) * (worst_of_psi[i + 1] - worst_of_psi[i]);
  };

  const auto env = environment::MakeEnvironment(scenario.orbit, study.period_s);
  const Eigen::Vector3d sun_S = Eigen::Vector3d::UnitX();  // in hold
  const sensor::Currents direct = sensor::MeasureCurrents(sensor, sun_S);
  for (double t = 0.0; t <= study.period_s + 1e-9; t += step_s) {
    const environment::SunSample sample = env->At(t);
    const Eigen::Vector3d body_N = (central == environment::Body::kMoon ? sample.moon_km
                                                                        : sample.earth_km)
                                       .normalized();
    const Eigen::Vector3d& sun_N = sample.sun_N;
    AlbedoOrbitPoint p;
    p.t_s = t;
    p.sun_zenith_rad = AngleBetween(sun_N, -body_N);
    p.sun_fraction = sample.fraction;
    // Hold: S's +X on the Sun; the nadir's part across the Sun line along +Y at roll 0.
    const double along = body_N.dot(sun_N);
    const double across = std::sqrt(std::max(0.0, 1.0 - along * along));
    auto hold_view = [&](double roll) {
      return AlbedoView{Eigen::Vector3d(along, across * std::cos(roll), across * std::sin(roll)),
                        sun_S, study.sin_angular_radius};
    };
    p.lit_visible_fraction = environment::LitVisibleFraction(hold_view(0.0));
    p.hold = environment::ReflectedCurrents(sensor, hold_view(0.0), study.albedo);
    for (double roll = 0.0; roll < kHalfPi - 1e-9; roll += DegToRad(3.0)) {
      p.hold_max = std::max(
          p.hold_max,
          Largest(environment::ReflectedCurrents(sensor, hold_view(roll), study.albedo)));
    }
    p.worst = std::max(p.hold_max, worst_at(p.sun_zenith_rad));
    sensor::Currents read, thresholded;
    for (int n = 0; n < 4; ++n) {
      read[n] = direct[n] * sample.fraction + p.hold[n];
      thresholded[n] = read[n] < study.threshold * i_max ? 0.0 : read[n];
    }
    for (const auto& estimator : estimators) {
      for (const auto& [currents, out] :
           {std::pair{&read, &p.error_rad}, std::pair{&thresholded, &p.error_threshold_rad}}) {
        const estimation::SunEstimate e = estimator->Estimate(*currents);
        out->push_back(e.ok() ? AngleBetween(e.sun_S, sun_S) : -1.0);
      }
    }
    study.points.push_back(std::move(p));
  }
  return study;
}

}  // namespace heliotrope::study

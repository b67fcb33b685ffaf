#include "heliotrope/sensor/pyramid_sensor.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/core/parameter_ranges.h"

namespace heliotrope::sensor {
namespace {

// cos 90° as the double computes it (6.1e-17, not 0): X ≤ this ⇔ arccos X ≥ 90° in double.
const double kCosHalfPi = std::cos(kHalfPi);

}  // namespace

double DefaultBeta() { return std::atan(std::sqrt(6.0)); }

PyramidSensorParams DefaultPyramidSensorParams() {
  return {.beta = DefaultBeta(), .alpha_m = DegToRad(70.0), .eps_pr = DegToRad(85.0), .i_max = 1.0};
}

void ValidatePyramidSensorParams(const PyramidSensorParams& params) {
  sim::CheckRanges(sim::Group::kSensor, &params);
}

double AlphaGr(double beta) { return std::atan(std::tan(beta) / std::sqrt(2.0)); }

double MinEpsPrWithoutSingleFace(double beta) {
  return std::acos(std::cos(AlphaGr(beta)) * std::cos(beta));
}

PyramidSensor::PyramidSensor(const PyramidSensorParams& params) : params_(params) {
  ValidatePyramidSensorParams(params);
  cos_beta_ = std::cos(params.beta);
  sin_beta_ = std::sin(params.beta);
  tan_beta_ = std::tan(params.beta);
  normals_ = {
      Eigen::Vector3d(cos_beta_, 0.0, sin_beta_), Eigen::Vector3d(cos_beta_, 0.0, -sin_beta_),
      Eigen::Vector3d(cos_beta_, sin_beta_, 0.0), Eigen::Vector3d(cos_beta_, -sin_beta_, 0.0)};
  cos_alpha_m_ = std::cos(params.alpha_m);
  k_numerator_ = 1.0 + tan_beta_ * std::tan(params.alpha_m);
  cos_eps_pr_ = std::cos(params.eps_pr);
}

double PyramidSensor::IlluminationFromCosAlpha(double cos_alpha) const {
  if (cos_alpha <= kCosHalfPi) return 0.0;
  if (cos_alpha >= cos_alpha_m_) return 1.0;
  // tan α from cos α; (1 − X)(1 + X) keeps 1 − X² accurate near X = 1.
  const double tan_alpha = std::sqrt((1.0 - cos_alpha) * (1.0 + cos_alpha)) / cos_alpha;
  return k_numerator_ / (1.0 + tan_beta_ * tan_alpha);
}

Currents MeasureCurrents(const PyramidSensor& sensor, const Eigen::Vector3d& sun_S) {
  return MeasureCurrentsWithIllumination(sensor, sun_S, sensor.IlluminationFromCosAlpha(sun_S.x()));
}

Currents MeasureCurrentsWithIllumination(const PyramidSensor& sensor, const Eigen::Vector3d& sun_S,
                                         double k) {
  Currents currents{0.0, 0.0, 0.0, 0.0};
  if (k == 0.0) return currents;
  const double scale = sensor.params().i_max * k;
  for (int n = 0; n < 4; ++n) {
    const double cos_eps = sun_S.dot(sensor.normals()[n]);
    currents[n] = cos_eps > sensor.cos_eps_pr() ? scale * cos_eps : 0.0;
  }
  return currents;
}

Currents MeasureCurrentsAt(const PyramidSensor& sensor, double alpha, double phi) {
  if (alpha >= kHalfPi) return {0.0, 0.0, 0.0, 0.0};
  return MeasureCurrents(sensor, SunFromAngles(alpha, phi));
}

Eigen::Vector3d NormalizeSunVector(const Eigen::Vector3d& v) {
  if (auto unit = TryNormalize(v)) return *unit;
  const char* why = v.allFinite() ? "is zero; give a non-zero vector"
                                  : "has a non-finite component; all three must be finite";
  throw std::invalid_argument(fmt::format("sun vector ({}, {}, {}) {}", v.x(), v.y(), v.z(), why));
}

}  // namespace heliotrope::sensor

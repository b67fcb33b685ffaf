#include "heliotrope/sensor/pyramid_sensor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/core/parameter_ranges.h"
#include "heliotrope/math/angles.h"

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

namespace {

// Rows per block of MeasureCurrentsRows: the branch-free pass over a block, then (rarely) the
// block again row by row when one of its rows is not in TryNormalize's fast path.
constexpr long kRowsPerBlock = 256;

}  // namespace

std::optional<long> MeasureCurrentsRows(const PyramidSensor& sensor,
                                        std::span<const double> sun_rows,
                                        std::span<double> currents_rows) {
  const long n = static_cast<long>(sun_rows.size() / 3);
  const double* __restrict in = sun_rows.data();
  double* __restrict out = currents_rows.data();
  const double i_max = sensor.params().i_max;
  const double cos_half_pi = kCosHalfPi;
  const double cos_alpha_m = sensor.cos_alpha_m();
  const double tan_beta = sensor.tan_beta();
  const double k_numerator = sensor.k_numerator();
  const double cos_eps_pr = sensor.cos_eps_pr();
  const double cb = sensor.cos_beta();
  const double sb = sensor.sin_beta();
  for (long begin = 0; begin < n; begin += kRowsPerBlock) {
    const long end = std::min(n, begin + kRowsPerBlock);
    const long m = end - begin;
    // The block's unit vectors as three columns, then the currents from them: short loops
    // without branches that keep the divisions and square roots in flight.
    double ux[kRowsPerBlock], uy[kRowsPerBlock], uz[kRowsPerBlock];
    long fast = 0;
    const double* rows = in + 3 * begin;
    for (long i = 0; i < m; ++i) {
      const double x = rows[3 * i], y = rows[3 * i + 1], z = rows[3 * i + 2];
      // TryNormalize's fast path: v / |v|, exact for a squared norm well inside the range
      // (the squared norm summed as Eigen sums it there).
      const double norm2 = Eigen::Vector3d(x, y, z).squaredNorm();
      fast += (norm2 > 1e-280) & (norm2 < 1e280);
      const double norm = std::sqrt(norm2);
      ux[i] = x / norm;
      uy[i] = y / norm;
      uz[i] = z / norm;
    }
    double* currents = out + 4 * begin;
    for (long i = 0; i < m; ++i) {
      const double u = ux[i];
      // IlluminationFromCosAlpha(u), every branch computed and one selected.
      const double tan_alpha = std::sqrt((1.0 - u) * (1.0 + u)) / u;
      const double shaded = k_numerator / (1.0 + tan_beta * tan_alpha);
      const double k = u <= cos_half_pi ? 0.0 : (u >= cos_alpha_m ? 1.0 : shaded);
      const double scale = i_max * k;
      const bool lit = k != 0.0;
      // The faces' normals (cos β, 0, ±sin β), (cos β, ±sin β, 0): each dot has two terms
      // (the zero term adds ±0 to the sum, which leaves it as it is; a test checks the
      // normals are these).
      const double along = u * cb;
      const double cos_eps[4] = {along + uz[i] * sb, along + uz[i] * -sb, along + uy[i] * sb,
                                 along + uy[i] * -sb};
      for (int f = 0; f < 4; ++f) {
        currents[4 * i + f] = (lit & (cos_eps[f] > cos_eps_pr)) ? scale * cos_eps[f] : 0.0;
      }
    }
    if (fast == end - begin) continue;
    for (long i = begin; i < end; ++i) {
      const std::optional<Eigen::Vector3d> unit =
          TryNormalize(Eigen::Vector3d(in[3 * i], in[3 * i + 1], in[3 * i + 2]));
      if (!unit) return i;
      const Currents c = MeasureCurrents(sensor, *unit);
      for (int f = 0; f < 4; ++f) out[4 * i + f] = c[static_cast<std::size_t>(f)];
    }
  }
  return std::nullopt;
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

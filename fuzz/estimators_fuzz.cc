// libFuzzer target: the sun-direction estimators on four arbitrary currents.
//
// Input: one byte choosing the sensor (bits 0-1) and how the currents are read (bit 2:
// raw IEEE doubles, which reach NaN, infinities, negatives and huge values; else fractions
// of I_max in [0, 1.25], which reach the physical region and just beyond), then four
// 8-byte currents, then three 8-byte raw doubles for the tracking estimator's gyro rate.
// Missing bytes read as zero.
//
// Properties, for every estimator (paper, model, wls, and tracking over two cycles):
// no crash or undefined behaviour (ASan + UBSan), a finite unit sun_S, the status that
// CheckCurrents gives the input (ok, no_sun, not_finite, negative, over_range) — or, for the
// estimators that fit the model (model, tracking), inconsistent where CheckCurrents says ok,
// with a finite residual above their consistency tolerance — and the boresight for every
// other status, `lit` = the number of non-zero currents when ok or inconsistent, the residual
// when ok (for model and tracking ModelResidual at sun_S, within the tolerance; 0 for the
// others), and finite unit candidates, spread and arc length.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>

#include "fuzz/fuzz_check.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/estimation/tracking_estimator.h"

namespace {

using heliotrope::estimation::EstimateStatus;
using heliotrope::estimation::SunEstimate;
namespace est = heliotrope::estimation;
namespace sensor = heliotrope::sensor;

double ReadDouble(const std::uint8_t* data, std::size_t size, std::size_t* at) {
  std::uint8_t bytes[8] = {};
  for (std::size_t k = 0; k < 8 && *at < size; ++k) bytes[k] = data[(*at)++];
  double value;
  std::memcpy(&value, bytes, sizeof value);
  return value;
}

std::uint64_t ReadWord(const std::uint8_t* data, std::size_t size, std::size_t* at) {
  std::uint64_t value = 0;
  for (std::size_t k = 0; k < 8 && *at < size; ++k)
    value |= std::uint64_t{data[(*at)++]} << (8 * k);
  return value;
}

bool IsUnit(const Eigen::Vector3d& v) { return v.allFinite() && std::abs(v.norm() - 1.0) <= 1e-9; }

// `tolerance`: the estimator's consistency tolerance; 0 for those that do not fit the model.
void CheckEstimate(const char* name, const SunEstimate& e, const sensor::PyramidSensor& s,
                   const sensor::Currents& i, double tolerance) {
  int face = -1;
  const EstimateStatus expected = est::CheckCurrents(i, s.params().i_max, &face);
  const bool inconsistent = tolerance > 0.0 && expected == EstimateStatus::kOk &&
                            e.status == EstimateStatus::kInconsistent;
  FUZZ_CHECK(e.status == expected || inconsistent, "%s: status %d, the input gives %d", name,
             static_cast<int>(e.status), static_cast<int>(expected));
  FUZZ_CHECK(IsUnit(e.sun_S), "%s: sun_S (%g, %g, %g) is not a finite unit vector", name,
             e.sun_S.x(), e.sun_S.y(), e.sun_S.z());
  int lit = 0;
  for (double c : i) lit += c > 0.0;
  if (inconsistent) {
    FUZZ_CHECK(std::isfinite(e.residual) && e.residual > tolerance,
               "%s: inconsistent with residual %g, tolerance %g", name, e.residual, tolerance);
    FUZZ_CHECK(e.lit == lit, "%s: lit %d, %d currents are non-zero", name, e.lit, lit);
  }
  if (!e.ok()) {
    FUZZ_CHECK(e.sun_S == Eigen::Vector3d(1, 0, 0), "%s: not ok, but not the boresight", name);
    if (expected != EstimateStatus::kNoSun && !inconsistent) {
      FUZZ_CHECK(e.bad_face == face, "%s: bad face %d, expected %d", name, e.bad_face, face);
    }
    return;
  }
  FUZZ_CHECK(e.lit == lit, "%s: lit %d, %d currents are non-zero", name, e.lit, lit);
  const double residual = tolerance > 0.0 ? est::ModelResidual(s, i, e.sun_S) : 0.0;
  FUZZ_CHECK(std::isfinite(e.residual) && std::abs(e.residual - residual) <= 1e-12,
             "%s: residual %g, expected %g", name, e.residual, residual);
  FUZZ_CHECK(tolerance == 0.0 || e.residual <= tolerance, "%s: ok with residual %g above %g", name,
             e.residual, tolerance);
  FUZZ_CHECK(e.n_candidates >= 0 && e.n_candidates <= 4, "%s: %d candidates", name, e.n_candidates);
  for (int k = 0; k < e.n_candidates; ++k) {
    FUZZ_CHECK(IsUnit(e.candidates[static_cast<std::size_t>(k)]),
               "%s: candidate %d not a unit vector", name, k);
  }
  FUZZ_CHECK(std::isfinite(e.spread_rad) && e.spread_rad >= 0.0 && e.spread_rad <= M_PI + 1e-12,
             "%s: spread %g", name, e.spread_rad);
  FUZZ_CHECK(std::isfinite(e.arc_length_rad) && e.arc_length_rad >= 0.0, "%s: arc length %g", name,
             e.arc_length_rad);
  FUZZ_CHECK(std::isfinite(e.alpha()) && std::isfinite(e.phi()), "%s: angles not finite", name);
}

struct Sensors {
  std::unique_ptr<sensor::PyramidSensor> sensor[4];
  std::unique_ptr<est::SunEstimator> estimators[4][3];
  std::unique_ptr<est::TrackingEstimator> tracking[4];
};

const Sensors& All() {
  static const Sensors all = [] {
    Sensors s;
    // The default (the specification's), a flatter pyramid, a steep one with a low cut-off, another I_max.
    const sensor::PyramidSensorParams params[4] = {
        {sensor::DefaultBeta(), 70.0 * M_PI / 180, 85.0 * M_PI / 180, 1.0},
        {55.0 * M_PI / 180, 60.0 * M_PI / 180, 89.0 * M_PI / 180, 1.0},
        {80.0 * M_PI / 180, 45.0 * M_PI / 180, 60.0 * M_PI / 180, 1.0},
        {sensor::DefaultBeta(), 75.0 * M_PI / 180, 90.0 * M_PI / 180, 3.5e-3},
    };
    const char* names[3] = {"paper", "model", "wls"};
    for (int k = 0; k < 4; ++k) {
      s.sensor[k] = std::make_unique<sensor::PyramidSensor>(params[k]);
      for (int n = 0; n < 3; ++n) s.estimators[k][n] = est::MakeEstimator(names[n], *s.sensor[k]);
      s.tracking[k] = std::make_unique<est::TrackingEstimator>(*s.sensor[k]);
    }
    return s;
  }();
  return all;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Sensors& all = All();
  const int which = data[0] & 3;
  const bool raw = (data[0] & 4) != 0;
  const sensor::PyramidSensor& s = *all.sensor[which];
  const double i_max = s.params().i_max;
  const double tolerance = est::kDefaultConsistencyTolerance;
  std::size_t at = 1;
  sensor::Currents currents;
  for (double& c : currents) {
    if (raw) {
      c = ReadDouble(data, size, &at);
    } else {
      // 0 stays 0 (a dark face); otherwise a fraction of I_max up to 1.25.
      const std::uint64_t w = ReadWord(data, size, &at);
      c = (w % 8 == 0) ? 0.0 : i_max * 1.25 * static_cast<double>(w >> 11) / 9007199254740992.0;
    }
  }
  Eigen::Vector3d w_B;
  for (int k = 0; k < 3; ++k) w_B[k] = ReadDouble(data, size, &at);

  const char* names[3] = {"paper", "model", "wls"};
  for (int n = 0; n < 3; ++n) {
    CheckEstimate(names[n], all.estimators[which][n]->Estimate(currents), s, currents,
                  n == 1 ? tolerance : 0.0);
  }
  est::TrackingState state;
  for (int cycle = 0; cycle < 2; ++cycle) {
    const SunEstimate e = all.tracking[which]->Update({currents, w_B, 0.1}, &state);
    CheckEstimate("tracking", e, s, currents, tolerance);
    FUZZ_CHECK(IsUnit(state.sun_S), "tracking: its state is not a finite unit vector");
  }
  return 0;
}

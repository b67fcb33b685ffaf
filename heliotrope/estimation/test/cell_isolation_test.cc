// Isolation of one faulty cell against independent truth: readings of a known Sun direction
// with a known fault injected on a known cell (the fault kinds the simulation injects: dead,
// stuck at a value, stuck at I_max, a gain), and fault-free readings of the sensor at the
// ends of its specified errors.

#include "heliotrope/estimation/cell_isolation.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"
#include "heliotrope/sensor/sensor_errors.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::estimation {
namespace {

using sensor::MeasureCurrents;
using sensor::PyramidSensor;

const PyramidSensor& DefaultSensor() {
  static const PyramidSensor sensor(sensor::DefaultPyramidSensorParams());
  return sensor;
}
const CellIsolator& DefaultIsolator() {
  static const CellIsolator isolator(DefaultSensor());
  return isolator;
}

enum class Fault { kDead, kStuck, kStuckAtMax, kGain };

// The reading of a cell with `fault` whose true current is `i` (I_max = 1): dead reads 0,
// stuck reads `value`, stuck at I_max reads 1, a gain multiplies, clipped at I_max as the
// channel saturates.
double Faulty(Fault fault, double i, double value) {
  switch (fault) {
    case Fault::kDead:
      return 0.0;
    case Fault::kStuck:
      return value;
    case Fault::kStuckAtMax:
      return 1.0;
    case Fault::kGain:
      return std::min(1.0, i * value);
  }
  return i;
}

RC_GTEST_PROP(CellIsolationProperty, AFaultThatIsSeenIsPinnedOnItsCellAndNeverOnAnother, ()) {
  const Eigen::Vector3d sun = *testing::SunInBand(0.0, DegToRad(89.9));
  const int cell = *rc::gen::inRange(0, 4);
  const auto fault = static_cast<Fault>(*rc::gen::inRange(0, 4));
  const double value =
      fault == Fault::kGain ? *testing::UniformReal(0.0, 3.0) : *testing::UniformReal(0.0, 1.0);
  sensor::Currents i = MeasureCurrents(DefaultSensor(), sun);
  const auto c = static_cast<std::size_t>(cell);
  i[c] = Faulty(fault, i[c], value);
  const CellIsolation r = DefaultIsolator().Isolate(i);
  RC_ASSERT(std::isfinite(r.residual));
  if (r.status == IsolationStatus::kNoneNeeded) return;  // not seen
  RC_TAG(std::string(IsolationStatusName(r.status)));
  // The other three are the truth's: excluding the faulty cell always fits.
  RC_ASSERT(r.suspect[c]);
  RC_ASSERT(r.residual_without[c] <= DefaultIsolator().tolerance());
  RC_ASSERT(r.status != IsolationStatus::kUnexplained);
  if (r.status == IsolationStatus::kIsolated) RC_ASSERT(r.face == cell);
  RC_ASSERT(r.n_suspects == static_cast<int>(std::count(r.suspect.begin(), r.suspect.end(), true)));
}

TEST(CellIsolationTest, NoFalseAlarmOnTheWorstSpecifiedSensor) {
  // The sensor at the ends of its specification (the campaign's dispersion: noise σ 0.002,
  // a 10-bit ADC, every face's bias (σ 0.002) and scale factor (σ 0.01) at ±3σ, the dark
  // threshold 0.01), and with noise and ADC alone, over Sun directions uniform on the whole
  // sphere, at the default tolerance: no reading needs a cell excluded.
  Rng rng(7);
  int seen = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d sun = rng.Normal3().normalized();
    for (const bool calibration : {true, false}) {
      sensor::SensorErrors errors;
      for (std::size_t n = 0; n < 4; ++n) {
        errors.scale[n] = calibration ? (rng.Uniform() < 0.5 ? -0.03 : 0.03) : 0.0;
        errors.bias[n] = calibration ? (rng.Uniform() < 0.5 ? -0.006 : 0.006) : 0.0;
      }
      errors.noise_sigma = 0.002;
      errors.adc_bits = 10;
      errors.dark_threshold = 0.01;
      const std::array<double, 4> z{rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
      const sensor::Currents i = sensor::ApplySensorErrors(
          DefaultSensor(), errors, MeasureCurrents(DefaultSensor(), sun), z);
      const CellIsolation r = DefaultIsolator().Isolate(i);
      seen += r.status != IsolationStatus::kNoneNeeded;
      EXPECT_EQ(r.status, IsolationStatus::kNoneNeeded)
          << i[0] << "," << i[1] << "," << i[2] << "," << i[3] << " residual " << r.residual;
    }
  }
  EXPECT_EQ(seen, 0);
}

TEST(CellIsolationTest, NamedGeometries) {
  const PyramidSensor& sensor = DefaultSensor();
  const CellIsolator& isolator = DefaultIsolator();
  // The Sun on the boresight: all four cells read cos β. A dead cell, a stuck one at I_max,
  // a gain of 2 (read 2 cos β): each pinned on its cell.
  const sensor::Currents bore = MeasureCurrents(sensor, Eigen::Vector3d::UnitX());
  for (int cell = 0; cell < 4; ++cell) {
    for (const Fault fault : {Fault::kDead, Fault::kStuckAtMax, Fault::kGain}) {
      sensor::Currents i = bore;
      i[static_cast<std::size_t>(cell)] = Faulty(fault, i[static_cast<std::size_t>(cell)], 2.0);
      const CellIsolation r = isolator.Isolate(i);
      EXPECT_NE(r.status, IsolationStatus::kNoneNeeded) << cell << " " << static_cast<int>(fault);
      EXPECT_TRUE(r.suspect[static_cast<std::size_t>(cell)]);
      EXPECT_EQ(r.likeliest, cell);
      EXPECT_LT(r.residual_without[static_cast<std::size_t>(cell)], 1e-12);
      EXPECT_GT(r.residual, isolator.tolerance());
      std::printf("boresight fault %d on %d: %s, suspects %d\n", static_cast<int>(fault), cell,
                  std::string(IsolationStatusName(r.status)).c_str(), r.n_suspects);
    }
  }
  // A dead cell past its cut-off reads what it would anyway: nothing to see. The Sun at
  // α = 80° in front of face 1 (+Z): only face 1 lit; face 2 (−Z) dead goes unseen.
  sensor::Currents edge = sensor::MeasureCurrentsAt(sensor, DegToRad(80.0), DegToRad(90.0));
  ASSERT_EQ(edge[1], 0.0);
  EXPECT_EQ(isolator.Isolate(edge).status, IsolationStatus::kNoneNeeded);
  // Two bad cells: all four at I_max (no direction lights any three that brightly).
  EXPECT_EQ(isolator.Isolate({1.0, 1.0, 1.0, 1.0}).status, IsolationStatus::kUnexplained);
  // A reading that is not one (NaN on a cell): the cell's exclusion explains the rest.
  sensor::Currents nan = bore;
  nan[3] = std::nan("");
  const CellIsolation r = IsolateCell(sensor, nan, kDefaultConsistencyTolerance);
  EXPECT_EQ(r.status, IsolationStatus::kIsolated);
  EXPECT_EQ(r.face, 3);
  EXPECT_TRUE(std::isinf(r.residual));
  EXPECT_THROW(CellIsolator(sensor, 0.0), ParameterError);
}

// The detectability map: over Sun directions uniform in the field of view (a Fibonacci
// lattice on the hemisphere α < 90°), for each fault kind on each cell, the fraction where
// the fault is seen (the four-cell reading inconsistent), where it is pinned on its cell, and
// where the suspects are several; a fault on one cell is never pinned on another. The
// number of directions is HELIOTROPE_DETECTABILITY_POINTS (default 60; docs/estimators.md
// quotes 4,000, release build).
struct FaultCase {
  const char* name;
  Fault fault;
  double value;
};

TEST(CellIsolationTest, DetectabilityMapOverTheFieldOfView) {
  const char* env = std::getenv("HELIOTROPE_DETECTABILITY_POINTS");
  const int points = env != nullptr ? std::max(1, std::atoi(env)) : 60;
  const FaultCase cases[] = {{"dead", Fault::kDead, 0.0},
                             {"stuck at 0.5 I_max", Fault::kStuck, 0.5},
                             {"stuck at I_max", Fault::kStuckAtMax, 1.0},
                             {"gain 0.5", Fault::kGain, 0.5},
                             {"gain 1.5", Fault::kGain, 1.5}};
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::printf(
      "| fault | cell | lit | seen | isolated | ambiguous (likeliest right) | unexplained |\n"
      "|---|---|---|---|---|---|---|\n");
  for (const FaultCase& fc : cases) {
    for (int cell = 0; cell < 4; ++cell) {
      const auto c = static_cast<std::size_t>(cell);
      int lit = 0, seen = 0, isolated = 0, ambiguous = 0, unexplained = 0, likeliest = 0;
      for (int k = 0; k < points; ++k) {
        const double x = 1.0 - (k + 0.5) / points;  // uniform in X on (0, 1): uniform area
        const double r = std::sqrt(1.0 - x * x);
        const Eigen::Vector3d sun(x, r * std::cos(golden * k), r * std::sin(golden * k));
        sensor::Currents i = MeasureCurrents(DefaultSensor(), sun);
        lit += i[c] > 0.0;
        i[c] = Faulty(fc.fault, i[c], fc.value);
        const CellIsolation iso = DefaultIsolator().Isolate(i);
        seen += iso.status != IsolationStatus::kNoneNeeded;
        isolated += iso.status == IsolationStatus::kIsolated;
        ambiguous += iso.status == IsolationStatus::kAmbiguous;
        unexplained += iso.status == IsolationStatus::kUnexplained;
        likeliest += iso.status == IsolationStatus::kAmbiguous && iso.likeliest == cell;
        EXPECT_TRUE(iso.status != IsolationStatus::kIsolated || iso.face == cell)
            << fc.name << " on cell " << cell << " pinned on " << iso.face;
        EXPECT_NE(iso.status, IsolationStatus::kUnexplained) << fc.name << " on cell " << cell;
      }
      const auto pct = [&](int n) { return 100.0 * n / points; };
      std::printf("| %s | %d | %.1f%% | %.1f%% | %.1f%% | %.1f%% (%.1f%%) | %.1f%% |\n", fc.name,
                  cell + 1, pct(lit), pct(seen), pct(isolated), pct(ambiguous), pct(likeliest),
                  pct(unexplained));
    }
  }
}

}  // namespace
}  // namespace heliotrope::estimation

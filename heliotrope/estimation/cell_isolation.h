#pragma once
/// Isolation of one faulty cell from the four currents alone (docs/estimators.md, "Three cells
/// and a faulty cell"): when no Sun direction explains all four readings within the
/// consistency tolerance (the model estimator's `inconsistent`), each cell in turn is left
/// out; a cell whose exclusion leaves the other three consistent — a direction fits them
/// within the tolerance — is a suspect, and a single suspect is the faulty cell.
///
/// What it cannot see: a fault that leaves the reading consistent. A dead cell that would be
/// dark anyway (the Sun past its ε_PR cut-off, or out of view) reads what it should; a dead,
/// stuck or scaled cell whose reading some other direction explains with the three others
/// (that direction then differs from the Sun's) is consistent too. Those faults go
/// undetected, not misidentified: the isolation names a cell only when excluding it alone
/// makes the reading consistent.

#include <array>
#include <string_view>

#include "heliotrope/estimation/model_estimator.h"
#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

enum class IsolationStatus {
  kNoneNeeded,   ///< the four readings are consistent: no cell needs excluding
  kIsolated,     ///< exactly one exclusion leaves a consistent reading: `face` is the cell
  kAmbiguous,    ///< several do: any of the `suspect` cells could be the culprit
  kUnexplained,  ///< none does: not one bad cell (two, or a reading no model gives)
};

/// "none_needed", "isolated", "ambiguous", "unexplained": as written in JSON and CSV.
std::string_view IsolationStatusName(IsolationStatus status);

struct CellIsolation {
  IsolationStatus status = IsolationStatus::kNoneNeeded;
  int face = -1;                  ///< the isolated cell (0…3) when kIsolated, else -1
  int n_suspects = 0;             ///< how many cells' exclusion leaves a consistent reading
  std::array<bool, 4> suspect{};  ///< suspect[n]: the three cells other than n are consistent
  /// [× I_max] The four-cell fit's miss (the model estimator's residual: of its estimate when
  /// consistent, of its best fit when not; 0 with no face lit). +∞ for a current that is not a
  /// reading at all (not finite, negative, over range).
  double residual = 0.0;
  /// [× I_max] The same for the three cells other than n; filled only when the four-cell
  /// reading is inconsistent (0 otherwise).
  std::array<double, 4> residual_without{};
  /// The suspect whose exclusion fits the rest best (smallest residual_without), -1 with no
  /// suspect; the isolated cell when kIsolated. A hint, not an isolation: with several
  /// suspects the tolerance lets more than one exclusion fit (docs/estimators.md).
  int likeliest = -1;
};

/// The isolation for one sensor and tolerance, built once (it holds the model estimator and
/// its search grid) and immutable: share it across runs and threads.
class CellIsolator {
 public:
  /// `tolerance` [× I_max]: the consistency tolerance (finite, > 0; ParameterError
  /// "consistency_tolerance" otherwise); the campaign's dispersed one by default.
  explicit CellIsolator(const sensor::PyramidSensor& sensor,
                        double tolerance = kDefaultConsistencyTolerance);
  /// The isolation of `currents`. Pure, allocation-free, never NaN; one model estimate when
  /// the reading is consistent, five when it is not.
  CellIsolation Isolate(const sensor::Currents& currents) const;
  double tolerance() const { return model_.consistency_tolerance(); }
  const ModelEstimator& model() const { return model_; }

 private:
  ModelEstimator model_;
};

/// CellIsolator(sensor, tolerance).Isolate(currents): for a single reading. Builds the
/// model's search grid each call (some µs); a loop should keep a CellIsolator. Pure,
/// allocation-free.
CellIsolation IsolateCell(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                          double tolerance);

}  // namespace heliotrope::estimation

#pragma once
/// The observers every run has (docs/control.md, "How the loop is composed"): they watch the
/// cycles and fill in RunResult; none changes what the spacecraft does.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "heliotrope/sim/cycle.h"

namespace heliotrope::sim {

/// The estimate against the truth: the largest α, φ and angle errors (RunResult), whether the
/// Sun was in view at the start, and the count of inconsistent readings.
class EstimateStatistics final : public CycleObserver {
 public:
  bool Observe(const SpacecraftModel& model, const RunState& state, const Cycle& cycle) override;
  void Report(RunResult* result) override;

 private:
  std::optional<double> first_in_view_s_;  // [s] when the Sun was first estimated
  bool sun_in_view_at_start_ = false;
  long inconsistent_ = 0;
  double max_alpha_err_rad_ = 0.0;
  double max_phi_err_rad_ = 0.0;
  double max_angle_err_rad_ = 0.0;
  double max_angle_err_after_10s_rad_ = 0.0;
};

/// Every mode change of the controller (RunResult::modes). Room for kReserved changes is
/// taken at set-up, so a run with fewer changes does not allocate in its cycles.
class ModeLog final : public CycleObserver {
 public:
  static constexpr std::size_t kReserved = 1024;
  ModeLog();
  bool Observe(const SpacecraftModel& model, const RunState& state, const Cycle& cycle) override;
  void Report(RunResult* result) override;

 private:
  std::vector<ModeChange> modes_;
};

/// docs/specification.md §5's success: pointing and every rate component within bounds,
/// in full sunlight (visible fraction 1), without a break, for the window; acquisition
/// counts from the first cycle in which the Sun is visible (fraction > 0). Ends the run at
/// success when the scenario asks; otherwise measures the re-acquisition after each eclipse
/// exit (RunResult). Room for kReserved re-acquisitions is taken at set-up.
class SuccessMonitor final : public CycleObserver {
 public:
  static constexpr std::size_t kReserved = 256;
  SuccessMonitor();
  bool Observe(const SpacecraftModel& model, const RunState& state, const Cycle& cycle) override;
  void Report(RunResult* result) override;

 private:
  // With an environment only (without one the light is constant: Observe).
  void WatchLight(const SpacecraftModel& model, const Cycle& cycle);

  std::int64_t window_start_ns_ = -1;  // start of the current success window; -1: none
  bool success_ = false;
  std::optional<double> acquisition_time_s_;
  std::int64_t first_visible_ns_ = -1;  // first cycle with fraction > 0; -1: not yet
  std::int64_t eclipse_ns_ = 0;         // cycles with fraction < 1, times the period
  bool eclipse_at_start_ = false;
  bool in_eclipse_ = false;             // the last cycle had fraction < 1
  std::vector<std::int64_t> pending_exits_ns_;  // eclipse exits after success, not yet
                                               // followed by a complete success window
  std::vector<double> reacquisitions_s_;
};

/// Hands each cycle's TraceRow to a callback.
class TraceRecorder final : public CycleObserver {
 public:
  explicit TraceRecorder(std::function<void(const TraceRow&)> trace) : trace_(std::move(trace)) {}
  bool Observe(const SpacecraftModel& model, const RunState& state, const Cycle& cycle) override;

 private:
  std::function<void(const TraceRow&)> trace_;
};

}  // namespace heliotrope::sim

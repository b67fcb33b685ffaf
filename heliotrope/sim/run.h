#pragma once
/// One run of a SpacecraftModel, one control cycle at a time (docs/control.md, "How the loop is
/// composed"). The model is immutable and shared; the run owns all that changes: RunState
/// (time, attitude and rates, the gyro's held sample, the estimator's and the controller's
/// state, the random generator, the thruster tally, the pulse buffer). Each cycle is a short
/// sequence of stages — sense, estimate, command, actuate — that fill in a Cycle, then the
/// observers (error statistics, mode log, success monitor, trace) see it, then propagate carries
/// the body to the next cycle. After set-up nothing in a cycle allocates.

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "heliotrope/sim/cycle.h"
#include "heliotrope/sim/observers.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::sim {

/// One run. Set up (construct, AddObserver), then Step until it returns false, then Result.
/// Only set-up and Result allocate.
class SimulationRun {
 public:
  /// The default sequence: sense, estimate, command, actuate (propagate always comes last).
  static std::vector<const CycleStage*> DefaultStages();

  /// `trace` (optional) receives every cycle's row.
  explicit SimulationRun(std::shared_ptr<const SpacecraftModel> model,
                         std::function<void(const TraceRow&)> trace = {},
                         std::vector<const CycleStage*> stages = DefaultStages());
  SimulationRun(const SimulationRun&) = delete;
  SimulationRun& operator=(const SimulationRun&) = delete;

  /// Adds an observer (not owned; it must outlive the run), after the built-in ones.
  void AddObserver(CycleObserver* observer);

  /// One control cycle: the stages, the observers, then — unless an observer ends the run
  /// or the next cycle would pass the time limit — propagation to the next cycle's start.
  /// Returns false once the run has ended.
  bool Step();

  bool ended() const { return state_.ended; }
  const RunState& state() const { return state_; }
  const SpacecraftModel& model() const { return *model_; }

  /// The run's figures (what the observers measured, the final state's).
  RunResult Result();

 private:
  std::shared_ptr<const SpacecraftModel> model_;
  std::vector<const CycleStage*> stages_;
  RunState state_;
  EstimateStatistics statistics_;
  ModeLog modes_;
  SuccessMonitor success_;
  std::optional<TraceRecorder> trace_;
  std::vector<CycleObserver*> observers_;
};

}  // namespace heliotrope::sim

#pragma once
/// The simulation split in two for a bench (docs/hil.md): the plant (the spacecraft, its
/// environment, its sensors and thrusters) on one side, the flight software (estimator,
/// guard, controller, fault management) on the other, exchanging one telemetry packet and one
/// command packet per control cycle (packets.h). The split is the cycle's own (sim/cycle.h):
/// the plant runs sense and actuate, the flight software estimate and command, on states of
/// their own. Nothing crosses but the packets' fields, and a lockstep run gives exactly what
/// the simulation gives in one process.
///
/// Pure and allocation-free per cycle; how the packets travel (a socket, a function call) is
/// the FlightLink's business.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "heliotrope/hil/packets.h"
#include "heliotrope/sim/cycle.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::hil {

/// The telemetry of a cycle once sensed: its number (t / period), its time, the currents
/// the cells give, the ADC counts when the sensor has an ADC (sensor_errors.adc_bits), the
/// gyro's held sample and whether it is new.
Telemetry MakeTelemetry(const sim::SpacecraftModel& model, const sim::RunState& state,
                        const sim::Cycle& cycle);

/// Whether a well-formed command fits the plant's model: the same thruster count, the valves
/// and the thruster under test among them, and every on-time within the control period.
bool CommandFits(const sim::SpacecraftModel& model, const Command& command);

/// The flight software of a model: the estimator, the guard, the controller and the fault
/// management, run on telemetry as the simulation runs them on its own sensing.
class FlightSoftware {
 public:
  explicit FlightSoftware(std::shared_ptr<const sim::SpacecraftModel> model);

  /// The command answering `telemetry`: each thruster's on-time from the cycle's start, the
  /// valves closed, and the housekeeping (estimate, mode, fault management). Telemetry comes
  /// in cycle order; a missed cycle is only a longer gap. Allocation-free.
  Command Step(const Telemetry& telemetry);

  const sim::SpacecraftModel& model() const { return *model_; }

 private:
  std::shared_ptr<const sim::SpacecraftModel> model_;
  sim::RunState state_;  ///< of which the flight software's parts are used
};

/// How the plant reaches the flight software.
class FlightLink {
 public:
  virtual ~FlightLink() = default;
  /// Sends the cycle's telemetry and returns the flight software's command for that cycle,
  /// well formed and fitting the model (CommandFits); nothing when none came in time (no
  /// thruster fires that cycle). Throws when the link is lost (its message says why).
  virtual std::optional<Command> Exchange(const Telemetry& telemetry) = 0;
};

/// The stage that takes the flight software's place in the plant's cycle: between sense and
/// actuate, it sends the telemetry and applies the command: the pulses, in the controller's
/// order, and the housekeeping, into the cycle (estimate, mode) and the run's fault
/// management state (flags, excluded cell, closed valves, the valve test, the decisions),
/// which the observers record as they would the simulation's own. Without a command the
/// estimate is unknown that cycle and no thruster fires; the valves stay as they were.
class FlightLinkStage final : public sim::CycleStage {
 public:
  explicit FlightLinkStage(FlightLink* link);
  void Run(const sim::SpacecraftModel& model, sim::RunState* state,
           sim::Cycle* cycle) const override;

 private:
  FlightLink* link_;
};

/// The plant's sequence around `stage`: sense, the link, actuate.
std::vector<const sim::CycleStage*> PlantStages(const FlightLinkStage& stage);

/// A link within the process: each packet encoded, decoded and handed to a FlightSoftware of
/// the same model, so that the whole path but the socket is exercised.
class InProcessLink final : public FlightLink {
 public:
  explicit InProcessLink(std::shared_ptr<const sim::SpacecraftModel> model);
  std::optional<Command> Exchange(const Telemetry& telemetry) override;

 private:
  FlightSoftware software_;
  std::uint16_t sequence_ = 0;
};

}  // namespace heliotrope::hil

#include "heliotrope/hil/split.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace heliotrope::hil {

Telemetry MakeTelemetry(const sim::SpacecraftModel& model, const sim::RunState& state,
                        const sim::Cycle& cycle) {
  Telemetry t;
  t.cycle = static_cast<std::uint32_t>(cycle.t_ns / model.period_ns);
  t.t_ns = cycle.t_ns;
  t.currents = cycle.reading.currents;
  const int bits = model.scenario.sensor_errors.adc_bits;
  if (bits > 0) {
    // The currents are the ADC's levels already (sensor::ApplySensorErrors): each is a whole
    // number of steps of I_max / (2^bits - 1).
    const double full_scale = model.sensor.params().i_max;
    const double steps = std::ldexp(1.0, bits) - 1.0;
    for (std::size_t n = 0; n < 4; ++n) {
      const double level = std::clamp(t.currents[n] / full_scale, 0.0, 1.0) * steps;
      t.counts[n] = static_cast<std::uint32_t>(std::lround(level));
    }
    t.adc_bits = static_cast<std::uint8_t>(bits);
  }
  for (int k = 0; k < 3; ++k) t.rate_B_rad_s[static_cast<std::size_t>(k)] = state.w_meas_B[k];
  t.status = state.gyro_sampled ? kStatusGyroSampled : 0;
  return t;
}

bool CommandFits(const sim::SpacecraftModel& model, const Command& command) {
  const int n = model.thrusters.size();
  if (command.thrusters != n) return false;
  // (The decoder has checked the closed valves and the test against `thrusters`.)
  const double period_s = model.scenario.control.period_s;
  return std::all_of(command.on_time_s.begin(), command.on_time_s.begin() + n,
                     [period_s](double on) { return on <= period_s; });
}

FlightSoftware::FlightSoftware(std::shared_ptr<const sim::SpacecraftModel> model)
    : model_(std::move(model)), state_(*model_) {}

Command FlightSoftware::Step(const Telemetry& telemetry) {
  const sim::SpacecraftModel& model = *model_;
  sim::Cycle cycle;
  cycle.t_ns = telemetry.t_ns;
  cycle.t_s = static_cast<double>(telemetry.t_ns) / 1e9;
  // The flight software's own ephemeris, when it rescales the currents by the distance.
  if (model.environment && model.scenario.orbit.onboard_sun_distance)
    cycle.sun.distance_au = model.environment->At(cycle.t_s).distance_au;
  cycle.reading.currents = telemetry.currents;
  state_.t_ns = telemetry.t_ns;
  for (int k = 0; k < 3; ++k)
    state_.w_meas_B[k] = telemetry.rate_B_rad_s[static_cast<std::size_t>(k)];
  state_.gyro_sampled = (telemetry.status & kStatusGyroSampled) != 0;
  sim::EstimateStage().Run(model, &state_, &cycle);
  sim::CommandStage().Run(model, &state_, &cycle);

  Command c;
  c.cycle = telemetry.cycle;
  c.thrusters = static_cast<std::uint8_t>(model.thrusters.size());
  // The controller's pulses all start at the cycle's start (CsoController::Pulses).
  for (int k = 0; k < state_.n_pulses; ++k) {
    const dynamics::Pulse& p = state_.pulses[static_cast<std::size_t>(k)];
    c.on_time_s[static_cast<std::size_t>(p.thruster)] = p.end_s;
  }
  const fault::FdirState& fdir = state_.fdir;
  c.closed = fdir.closed;
  c.mode = static_cast<std::uint8_t>(cycle.mode);
  c.commanded = cycle.commanded;
  c.status = static_cast<std::uint8_t>(cycle.estimate.status);
  c.lit = static_cast<std::uint8_t>(cycle.estimate.lit);
  for (int k = 0; k < 3; ++k) c.sun_S[static_cast<std::size_t>(k)] = cycle.estimate.sun_S[k];
  c.fdir_flags = fdir.flags;
  c.excluded_face = static_cast<std::int8_t>(fdir.excluded_face);
  c.testing = static_cast<std::int8_t>(
      fdir.testing >= 0 ? fdir.candidates[static_cast<std::size_t>(fdir.testing)] : -1);
  c.detections = static_cast<std::uint8_t>(fdir.n_events);
  for (int k = 0; k < fdir.n_events; ++k) {
    const fault::FdirEvent& e = fdir.events[static_cast<std::size_t>(k)];
    c.detection[static_cast<std::size_t>(k)] = {.component = static_cast<std::uint8_t>(e.component),
                                                .index = static_cast<std::uint8_t>(e.index),
                                                .isolated = e.isolated,
                                                .detected_s = e.detected_s};
  }
  return c;
}

FlightLinkStage::FlightLinkStage(FlightLink* link) : link_(link) {
  if (link_ == nullptr) throw std::invalid_argument("FlightLinkStage: a null link");
}

namespace {

// The command's pulses in the order the controller makes them (CsoController::Pulses: the
// groups of x, y and z, each thruster in one group at most), then any thruster of no group
// that an external flight software fires, in index order: the order in which the torques
// are summed, so that the body moves as in the simulation to the last bit.
void CommandPulses(const sim::SpacecraftModel& model, const Command& c, sim::RunState* state) {
  const dynamics::ThrusterSet& believed = model.controller.thrusters();
  std::uint32_t placed = 0;
  int n = 0;
  auto place = [&](int k) {
    if ((placed >> k & 1U) != 0) return;
    placed |= 1U << k;
    const double on = c.on_time_s[static_cast<std::size_t>(k)];
    if (on > 0.0) state->pulses[static_cast<std::size_t>(n++)] = {k, 0.0, on};
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (const int sign : {1, -1}) {
      for (const int k : believed.group(axis, sign)) {
        if (k < model.thrusters.size()) place(k);
      }
    }
  }
  for (int k = 0; k < model.thrusters.size(); ++k) place(k);
  state->n_pulses = n;
}

// The flight software's housekeeping, where the observers look for it.
void ApplyHousekeeping(const Command& c, sim::RunState* state, sim::Cycle* cycle) {
  cycle->mode = static_cast<control::Mode>(c.mode);
  cycle->commanded = c.commanded;
  cycle->estimate.status = static_cast<estimation::EstimateStatus>(c.status);
  cycle->estimate.lit = c.lit;
  cycle->estimate.sun_S = {c.sun_S[0], c.sun_S[1], c.sun_S[2]};
  fault::FdirState& fdir = state->fdir;
  fdir.flags = c.fdir_flags;
  fdir.excluded_face = c.excluded_face;
  fdir.closed = c.closed;
  // The thruster under test, as the one candidate (the trace reads candidates[testing]).
  fdir.testing = c.testing >= 0 ? 0 : -1;
  fdir.candidates[0] = c.testing >= 0 ? c.testing : 0;
  fdir.n_candidates = c.testing >= 0 ? 1 : 0;
  fdir.n_events = c.detections;
  for (int k = 0; k < c.detections; ++k) {
    const Detection& d = c.detection[static_cast<std::size_t>(k)];
    fdir.events[static_cast<std::size_t>(k)] = {
        .component = static_cast<fault::Component>(d.component),
        .index = d.index,
        .detected_s = d.detected_s,
        .isolated = d.isolated};
  }
}

}  // namespace

void FlightLinkStage::Run(const sim::SpacecraftModel& model, sim::RunState* state,
                          sim::Cycle* cycle) const {
  const std::optional<Command> command = link_->Exchange(MakeTelemetry(model, *state, *cycle));
  state->n_pulses = 0;
  if (!command) return;
  CommandPulses(model, *command, state);
  ApplyHousekeeping(*command, state, cycle);
}

std::vector<const sim::CycleStage*> PlantStages(const FlightLinkStage& stage) {
  return {&sim::SenseStage(), &stage, &sim::ActuateStage()};
}

InProcessLink::InProcessLink(std::shared_ptr<const sim::SpacecraftModel> model)
    : software_(std::move(model)) {}

std::optional<Command> InProcessLink::Exchange(const Telemetry& telemetry) {
  const Decoded<Telemetry> received = DecodeTelemetry(EncodeTelemetry(telemetry, sequence_));
  if (received.fault != PacketFault::kNone)
    throw std::logic_error("InProcessLink: the telemetry does not decode");
  const Decoded<Command> answer =
      DecodeCommand(EncodeCommand(software_.Step(received.payload), sequence_));
  sequence_ = static_cast<std::uint16_t>((sequence_ + 1) % kSequenceModulus);
  if (answer.fault != PacketFault::kNone || !CommandFits(software_.model(), answer.payload))
    throw std::logic_error("InProcessLink: the command does not decode or fit");
  return answer.payload;
}

}  // namespace heliotrope::hil

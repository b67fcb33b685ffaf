// The stages of one control cycle (cycle.h): sense, estimate, command, propagate.

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <span>

#include "heliotrope/dynamics/gyro.h"
#include "heliotrope/environment/eclipse.h"
#include "heliotrope/estimation/consistency.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/sensor_errors.h"
#include "heliotrope/sim/cycle.h"

namespace heliotrope::sim {
namespace {

// [-] Below this ρ (R/d)², a bound on a body's reflected current in I_max, the body is left
// out: a tenth of the accuracy floor of docs/albedo.md (the Moon seen from the Earth, 2.5e-6).
constexpr double kNegligibleAlbedo = 1e-6;

// The sunlight the Moon and the Earth reflect onto the cells (docs/albedo.md), in the true
// sensor frame, for the Sun at the spacecraft's distance: into cycle->albedo, and the run's
// largest.
void SenseReflectedLight(const SpacecraftModel& model, const Eigen::Vector3d& sun_true_S,
                         RunState* state, Cycle* cycle) {
  const Eigen::Matrix3d& R_SB = model.misaligned ? model.R_SB_true : model.R_SB;
  const double irradiance = 1.0 / (cycle->sun.distance_au * cycle->sun.distance_au);
  const environment::AlbedoParams& params = model.scenario.albedo;
  struct Seen {
    environment::Body body;
    const Eigen::Vector3d* at_km;
    double radius_km;
  };
  const std::array<Seen, 2> bodies{{
      {environment::Body::kMoon, &cycle->sun.moon_km, environment::kMoonRadiusKm},
      {environment::Body::kEarth, &cycle->sun.earth_km, environment::kEarthRadiusKm},
  }};
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double rho = environment::AlbedoOf(params, bodies[b].body);
    const double distance_km = bodies[b].at_km->norm();
    if (!(distance_km > bodies[b].radius_km)) continue;  // not known (zero), or inside
    const double k = bodies[b].radius_km / distance_km;
    if (!(rho * k * k >= kNegligibleAlbedo)) continue;
    // The other body may hide this one's disc (the Earth behind the Moon, seen from lunar
    // orbit): its visible part, as for the Sun's disc, taken as uniformly bright.
    const Seen& other = bodies[1 - b];
    double visible = 1.0;
    if (other.at_km->norm() > other.radius_km) {
      visible = environment::VisibleFraction(*bodies[b].at_km, bodies[b].radius_km, *other.at_km,
                                             other.radius_km);
      if (!(visible > 0.0)) continue;
    }
    const environment::AlbedoView view{
        .body_S = R_SB * (state->x.q_NB.conjugate() * (*bodies[b].at_km / distance_km)),
        .sun_S = sun_true_S,
        .sin_angular_radius = k};
    const sensor::Currents reflected = state->albedo[b].At(model.sensor, view, rho);
    for (std::size_t n = 0; n < 4; ++n) cycle->albedo[n] += reflected[n] * irradiance * visible;
  }
  for (double current : cycle->albedo) {
    state->max_albedo_current =
        std::max(state->max_albedo_current, current / model.sensor.params().i_max);
  }
}

// The four currents for the true Sun in S: through the true, misaligned frame; with an
// environment scaled by the visible fraction and the distance (IrradianceScale), and the
// Moon's and the Earth's reflected light added (SenseReflectedLight); then the cells'
// injected scale and noise faults, the sensor's errors (which act on what the cells give),
// and the channels' dead and stuck faults. Draws sensor noise, then a noisy cell's.
void SenseCells(const SpacecraftModel& model, RunState* state, Cycle* cycle) {
  const Scenario& s = model.scenario;
  sensor::Currents& currents = cycle->reading.currents;
  const Eigen::Vector3d sun_true_S =
      model.misaligned ? Eigen::Vector3d(model.R_SB_true * cycle->sun_B) : cycle->sun_S;
  currents = sensor::MeasureCurrents(model.sensor, sun_true_S);
  if (model.environment) {
    const double scale = environment::IrradianceScale(cycle->sun);
    for (double& current : currents) current *= scale;
  }
  if (model.albedo) {
    SenseReflectedLight(model, sun_true_S, state, cycle);
    for (std::size_t n = 0; n < 4; ++n) currents[n] += cycle->albedo[n];
  }
  Rng& rng = state->rng;
  std::array<double, 4> z{};
  if (!model.ideal_sensor) z = {rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
  if (model.faults.cells) [[unlikely]] {
    std::array<double, 4> z_fault{};
    if (model.faults.cells_noisy && fault::NoisyCellActive(s.faults, cycle->t_s)) {
      z_fault = {rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
    }
    fault::ApplyCellFaultsAtCell(s.faults, cycle->t_s, model.sensor.params().i_max, z_fault,
                                 &currents);
  }
  if (!model.ideal_sensor) {
    currents = sensor::ApplySensorErrors(model.sensor, s.sensor_errors, currents, z);
  }
  if (model.faults.cells) [[unlikely]] {
    fault::ApplyCellFaultsAtOutput(s.faults, cycle->t_s, model.sensor.params().i_max, &currents);
  }
  cycle->sensed = currents;
}

// The gyro's sample when one is due, with its injected faults. Draws gyro noise, then a noisy
// gyro fault's.
void SenseGyro(const SpacecraftModel& model, RunState* state, double t_s) {
  state->gyro_sampled = state->t_ns >= state->next_gyro_ns;
  if (!state->gyro_sampled) return;
  const Scenario& s = model.scenario;
  const Eigen::Vector3d draw = model.ideal_gyro ? Eigen::Vector3d::Zero() : state->rng.Normal3();
  const Eigen::Vector3d w = dynamics::MeasureRate(s.gyro, state->x.w_NB_B, draw);
  if (model.faults.gyro) [[unlikely]] {
    const Eigen::Vector3d z_fault =
        model.faults.gyro_noisy && fault::NoisyGyroActive(s.faults, t_s) ? state->rng.Normal3()
                                                                         : Eigen::Vector3d::Zero();
    state->w_meas_B = fault::ApplyGyroFaults(s.faults, t_s, state->w_meas_B, w, z_fault);
  } else {
    state->w_meas_B = w;
  }
  state->next_gyro_ns += model.gyro_period_ns;
}

// The true Sun in B and S (the environment's at the cycle's time, else the fixed one), the
// four currents (SenseCells) and the gyro's sample when one is due (SenseGyro).
class Sense final : public CycleStage {
 public:
  void Run(const SpacecraftModel& model, RunState* state, Cycle* cycle) const override {
    if (model.environment) {
      cycle->sun = model.environment->At(cycle->t_s);
      cycle->sun_B = state->x.q_NB.conjugate() * cycle->sun.sun_N;
    } else {  // the fixed Sun; cycle->sun keeps its defaults (Cycle::sun)
      cycle->sun_B = state->x.q_NB.conjugate() * model.sun_N;
    }
    cycle->sun_S = model.R_SB * cycle->sun_B;  // where the software believes the sensor is
    SenseCells(model, state, cycle);
    SenseGyro(model, state, cycle->t_s);
  }
};

// The estimator's cycle (with the measured rate in S over the control period), then the
// guard's choice of the vector to steer by. With an environment and an onboard ephemeris
// (orbit.onboard_sun_distance) the flight software first rescales the currents to 1 AU by the
// distance it knows, saturating at full scale I_max as the cells would at 1 AU: a cell that
// reads full scale beyond 1 AU (its scale factor above 1) would otherwise read above I_max,
// which the estimators reject as a fault. It never knows the shadow.
class Estimate final : public CycleStage {
 public:
  void Run(const SpacecraftModel& model, RunState* state, Cycle* cycle) const override {
    if (model.environment && model.scenario.orbit.onboard_sun_distance) {
      const double d2 = cycle->sun.distance_au * cycle->sun.distance_au;
      const double full_scale = model.sensor.params().i_max;
      for (double& current : cycle->reading.currents) current = std::min(current * d2, full_scale);
    }
    if (model.fsw_dark_threshold > 0.0) [[unlikely]] {
      for (double& current : cycle->reading.currents) {
        if (current < model.fsw_dark_threshold) current = 0.0;
      }
    }
    fault::FdirState& fdir = state->fdir;
    const Eigen::Vector3d w_gyro_S = model.R_SB * state->w_meas_B;
    cycle->reading.excluded_face = fdir.excluded_face;
    cycle->reading.w_S = fault::RateToUse(fdir, w_gyro_S);
    cycle->w_fsw_B = (fdir.flags & (fault::kGyroReplaced | fault::kGyroCorrected)) != 0
                         ? Eigen::Vector3d(model.R_BS * cycle->reading.w_S)
                         : state->w_meas_B;
    cycle->reading.dt_s = model.scenario.control.period_s;
    cycle->estimate = model.estimator->Update(cycle->reading, &state->estimator);
    cycle->guide_S = cycle->estimate.sun_S;
    if (cycle->estimate.ok() && model.scenario.guard_estimate) {
      cycle->guide_S =
          estimation::GuardEstimate(model.sensor, cycle->reading.currents, cycle->estimate,
                                    model.scenario.consistency_tolerance, fdir.excluded_face)
              .sun_S;
    }
    fault::MonitorSensors(model.fdir, cycle->t_s, cycle->reading.currents, cycle->estimate,
                          w_gyro_S, &fdir);
  }
};

// The control law and its thruster pulses (around the valves the FDIR has closed and with
// the groups' effectiveness it believes); with control off, no pulses. A coasting estimate
// (the tracking estimator through an eclipse) is steered by like an estimate. The FDIR's
// thruster monitor sees the commands.
class Command final : public CycleStage {
 public:
  void Run(const SpacecraftModel& model, RunState* state, Cycle* cycle) const override {
    state->controller.closed_thrusters = state->fdir.closed;
    state->controller.group_gain = state->fdir.group_gain;
    Control(model, state, cycle);
    if (!fault::RateKnown(model.fdir, state->fdir)) [[unlikely]] state->n_pulses = 0;
    // The monitor sees the pulses as commanded, before the plant's faults and closed valves.
    fault::MonitorThrusters(
        model.fdir, cycle->t_s, state->gyro_sampled, state->w_meas_B,
        std::span(state->pulses.data(), static_cast<std::size_t>(state->n_pulses)), &state->fdir);
  }

 private:
  static void Control(const SpacecraftModel& model, RunState* state, Cycle* cycle) {
    state->n_pulses = 0;
    cycle->mode = control::Mode::kRateDamping;
    cycle->commanded = model.scenario.control_enabled;
    if (!cycle->commanded) return;
    const control::ControlOutput out = model.controller.Step(
        {.sun_valid = cycle->estimate.ok() ||
                      cycle->estimate.status == estimation::EstimateStatus::kCoasting,
         .sun_S = cycle->guide_S,
         .w_B = cycle->w_fsw_B},
        &state->controller);
    cycle->mode = out.mode;
    state->n_pulses = model.controller.Pulses(out, state->pulses);
  }
};

// The thrusters as commanded, then the injected faults, which act whether or not the
// controller ran (a stuck-on thruster fires regardless); a closed valve stops its thruster,
// stuck on or not.
class Actuate final : public CycleStage {
 public:
  void Run(const SpacecraftModel& model, RunState* state, Cycle* cycle) const override {
    if (model.faults.thrusters) [[unlikely]] {
      fault::ApplyThrusterFaults(model.scenario.faults, cycle->t_s, model.scenario.control.period_s,
                                 state->pulses, &state->n_pulses);
    }
    if (state->fdir.closed != 0) [[unlikely]] {
      const std::uint32_t closed = state->fdir.closed;
      const auto end = std::remove_if(
          state->pulses.begin(), state->pulses.begin() + state->n_pulses,
          [closed](const dynamics::Pulse& p) { return (closed >> p.thruster & 1U) != 0; });
      state->n_pulses = static_cast<int>(end - state->pulses.begin());
    }
  }
};

[[gnu::cold, gnu::noinline]] std::string DivergedWhy(double t_s, const dynamics::BodyState& last,
                                                     const dynamics::BodyState& next,
                                                     double step_s) {
  return next.q_NB.coeffs().allFinite() && next.w_NB_B.allFinite()
             ? fmt::format(
                   "the body rate diverged in the cycle from t = {} s: |w| = {} deg/s turns "
                   "more than 1 rad per integration step of {} s, beyond what the step resolves",
                   t_s, RadToDeg(next.w_NB_B.norm()), step_s)
             : fmt::format(
                   "the state became non-finite in the cycle from t = {} s (|w| was {} deg/s)", t_s,
                   RadToDeg(last.w_NB_B.norm()));
}

// The true body through the cycle under the pulses and the disturbance. Beyond 1 rad per
// step RK4 no longer follows the motion: the run ends as a failure, with the last state the
// step resolves.
class Propagate final : public CycleStage {
 public:
  void Run(const SpacecraftModel& model, RunState* state, Cycle* cycle) const override {
    const Scenario& s = model.scenario;
    const dynamics::BodyState next = dynamics::PropagateCycle(
        model.body, model.thrusters, state->x,
        std::span(state->pulses.data(), static_cast<std::size_t>(state->n_pulses)),
        s.control.period_s, s.step_s, s.disturbance_B, &state->tally);
    // (A NaN rate fails the comparison; a non-finite attitude needs a non-finite rate.)
    if (!(next.w_NB_B.squaredNorm() <= model.max_rate_sq) || !std::isfinite(next.q_NB.w()))
        [[unlikely]] {
      state->failure = DivergedWhy(cycle->t_s, state->x, next, s.step_s);
      state->ended = true;
      return;
    }
    state->x = next;
  }
};

}  // namespace

const CycleStage& SenseStage() {
  static const Sense stage;
  return stage;
}
const CycleStage& EstimateStage() {
  static const Estimate stage;
  return stage;
}
const CycleStage& CommandStage() {
  static const Command stage;
  return stage;
}
const CycleStage& ActuateStage() {
  static const Actuate stage;
  return stage;
}
const CycleStage& PropagateStage() {
  static const Propagate stage;
  return stage;
}

}  // namespace heliotrope::sim

#pragma once
/// What one control cycle is made of (docs/control.md, "How the loop is composed"): the run's
/// state, the cycle's data as the stages fill it in, the stages and the observers.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>

#include "heliotrope/control/controller.h"
#include "heliotrope/dynamics/rigid_body.h"
#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/environment/albedo.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/fault/fdir.h"
#include "heliotrope/math/random.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/sim/spacecraft_model.h"

namespace heliotrope::sim {

/// All that one run changes. Built from the model's scenario; one per run, never shared.
struct RunState {
  explicit RunState(const SpacecraftModel& model);

  std::int64_t t_ns = 0;  ///< [ns] the current cycle's start
  dynamics::BodyState x;  ///< the true attitude q_NB and rate w_NB_B
  Rng rng;                ///< the run's random generator (sensor and gyro noise)
  Eigen::Vector3d w_meas_B = Eigen::Vector3d::Zero();  ///< [rad/s] the gyro's held sample
  std::int64_t next_gyro_ns = 0;                       ///< [ns] when the gyro samples next
  estimation::EstimatorState estimator;
  control::ControllerState controller;
  dynamics::ThrusterTally tally;
  std::array<dynamics::Pulse, dynamics::kMaxPulses> pulses{};  ///< this cycle's, front n_pulses
  int n_pulses = 0;
  fault::FdirState fdir;  ///< the fault management's memory
  bool gyro_sampled = false;  ///< a new gyro sample this cycle
  /// The reflected light's last computations, the Moon's and the Earth's (SpacecraftModel::albedo)
  std::array<environment::ReflectedLightCache, 2> albedo;
  double max_albedo_current = 0.0;  ///< [× I_max] on any cell so far
  bool ended = false;   ///< the run is over
  std::string failure;  ///< why it stopped as a failure (RunResult::failure), else empty
};

/// What the stages hand on within one cycle, at the cycle's start time.
struct Cycle {
  std::int64_t t_ns = 0;                               ///< [ns]
  double t_s = 0.0;                                    ///< [s]
  /// sense: the environment's Sun at t_s. Without an environment it keeps its defaults, 1 AU
  /// and fully visible, and its sun_N is not set: the Sun is the model's fixed sun_N then
  /// (sun_B and sun_S below hold the true Sun in either case).
  environment::SunSample sun;
  Eigen::Vector3d sun_B = Eigen::Vector3d::Zero();     ///< [-] the true Sun in B
  Eigen::Vector3d sun_S = Eigen::Vector3d::Zero();     ///< [-] the true Sun in the nominal S
  estimation::Reading reading;                         ///< sense: the currents (estimate: the rate)
  sensor::Currents albedo{0.0, 0.0, 0.0, 0.0};  ///< [current unit] sense: the reflected light in them
  /// [current unit] sense: the currents as the cells give them (the estimate stage may rescale
  /// reading.currents for the flight software)
  sensor::Currents sensed{0.0, 0.0, 0.0, 0.0};
  estimation::SunEstimate estimate;                    ///< estimate
  /// [rad/s] estimate: the rate the flight software uses, in B: the gyro's, or once the FDIR
  /// has replaced it, the rate from the Sun fixes
  Eigen::Vector3d w_fsw_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d guide_S = Eigen::Vector3d::UnitX();  ///< [-] estimate: what to steer by
  bool commanded = false;  ///< command: the controller ran (control enabled)
  control::Mode mode = control::Mode::kRateDamping;  ///< command
};

/// One step of a cycle. Stages are stateless and shared: what a run must remember lives in
/// RunState. A new component (an eclipse, albedo on the cells, an injected fault, a flight
/// computer across a socket) is a stage placed in the sequence, or replacing one.
class CycleStage {
 public:
  virtual ~CycleStage() = default;
  virtual void Run(const SpacecraftModel& model, RunState* state, Cycle* cycle) const = 0;
};

/// The stages of docs/control.md: the true Sun and the sensors; the estimator and the guard;
/// the controller, its pulses and the thruster monitor; the thrusters' injected faults and
/// closed valves acting on the pulses; the body carried through the cycle (which ends the
/// run as a failure when it diverges). Estimate and command are the flight software's, the
/// others the plant's (docs/hil.md splits them across a socket).
const CycleStage& SenseStage();
const CycleStage& EstimateStage();
const CycleStage& CommandStage();
const CycleStage& ActuateStage();
const CycleStage& PropagateStage();

/// Sees every cycle after the command stage, before propagation; at the end writes what it
/// measured into the result. Observers belong to one run and may keep state; Observe must
/// not allocate.
class CycleObserver {
 public:
  virtual ~CycleObserver() = default;
  /// Returns true to end the run after this cycle (the success monitor does, at success).
  virtual bool Observe(const SpacecraftModel& model, const RunState& state, const Cycle& cycle) = 0;
  /// Writes its figures into `result` (called once, in order, when the run's result is made).
  virtual void Report(RunResult* /*result*/) {}
};

}  // namespace heliotrope::sim

#pragma once
/// The CSO control law and its modes (docs/specification.md §5). The paper takes the law from its
/// ref. [6], which is not available; this is our design, documented in docs/control.md.
///
/// Per axis i, with J_i the diagonal inertia, ω_n the bandwidth and ζ the damping:
///   K_p,i = 4 J_i ω_n², K_d,i = 2 ζ J_i ω_n   (σ ≈ θ/4 for small angles, so the loop is a
///   second-order system with natural frequency ω_n and damping ζ about each axis);
///   rate command ω_c = −(K_p/K_d) σ, limited in norm to the turn-rate limit;
///   demand u_i = K_d,i (ω_c,i − ω_i)  (= −K_p σ − K_d ω while the limit is not active);
///   relay: fire the ± couple of axis i while the rate error exceeds the dead band, with
///   hysteresis (start above `rate_deadband`, stop below `rate_deadband·(1 − hysteresis)`),
///   for on-time |u_i|·T / τ_couple, at least the minimum on-time and at most the period T.
/// Modes: search (no face lit: a constant rate about a body axis perpendicular to the
/// sensor boresight, the other rates damped; after 0.55 turn without the Sun the axis
/// changes to the other perpendicular, boresight × axis, since a Sun near the first axis
/// stays at the edge of the field of view) for at most `search_max_turns` revolutions of
/// search angle, then wait (the rates damped to the dead band and held: no fuel but on rate
/// damping, for a Sun hidden by an eclipse) until `search_retry_s` has passed, then the
/// bounded search again. A reading ends a search at once, and a wait once it has lasted
/// `sun_confirm_s`; the bound and the wait count from the last time a reading lasted that
/// long (or the last retry), so brief readings in the dark do not unbind the search. Rate damping
/// (a rate component above `rate_damping_enter`, until all are below `rate_damping_exit`), turn,
/// and hold (α_c below `hold_enter`, until it exceeds `hold_exit`).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "heliotrope/control/cso_guidance.h"
#include "heliotrope/dynamics/rigid_body.h"
#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/sensor_mount.h"

namespace heliotrope::control {

enum class Mode { kRateDamping, kSearch, kTurn, kHold, kWait };

/// "rate_damping", "search", "turn", "hold", "wait".
std::string_view ModeName(Mode mode);

struct ControllerParams {
  double period_s = 0.1;                               ///< [s] control cycle
  double bandwidth_rad_s = 0.1;                        ///< [rad/s] ω_n of each axis' attitude loop
  double damping = 1.0;                                ///< [-] ζ
  double rate_limit_rad_s = 0.017453292519943295;      ///< [rad/s] turn-rate limit (1°/s)
  double rate_deadband_rad_s = 2.6179938779914941e-4;  ///< [rad/s] relay start (0.015°/s)
  double hysteresis = 0.67;  ///< [-] relay stops below deadband·(1 − hysteresis)
  double rate_damping_enter_rad_s = 0.020943951023931952;    ///< [rad/s] 1.2°/s, any axis
  double rate_damping_exit_rad_s = 0.013962634015954637;     ///< [rad/s] 0.8°/s, all axes
  double search_rate_rad_s = 0.008726646259971648;           ///< [rad/s] 0.5°/s
  Eigen::Vector3d search_axis_B = Eigen::Vector3d::UnitX();  ///< [-] ⟂ to the boresight in B
  /// [-] revolutions of search angle (search rate × time) one search makes before it waits:
  /// one pass of the search pattern, 0.55 turn about each axis (docs/control.md)
  double search_max_turns = 1.1;
  double search_retry_s = 3000.0;  ///< [s] time in wait before the search is tried again
  /// [s] how long a reading must last without a break to count as the Sun found: only then
  /// do the bounded search and the wait start afresh, and only then does a reading end a
  /// wait. Shorter readings (a biased cell's noise in the dark) are spells of the dark.
  double sun_confirm_s = 2.0;
  double hold_enter_rad = 0.017453292519943295;  ///< [rad] α_c below which the mode is hold (1°)
  double hold_exit_rad = DegToRad(3.0);  ///< [rad] α_c above which hold returns to turn (3°)
  Eigen::Vector3d e_target_B{0.0, 0.0, -1.0};  ///< [-] eq. (8): the commanded Sun direction in B
};

/// Throws ParameterError naming the member (value and range in SI) when a value is out of
/// the range of its row of sim::Parameters() (positive gains and periods, 0 ≤ hysteresis < 1,
/// unit-able target and search axis), or breaks a rule between members: exit ≤ enter
/// thresholds; and for the sensor's `mount` (the controller reads the sensor through it): a
/// proper rotation R_BS, the search axis ⟂ the boresight R_BS·x_S.
void ValidateControllerParams(const ControllerParams& params, const sensor::SensorMount& mount);

/// What the controller knows in a cycle.
struct ControlInput {
  bool sun_valid = false;  ///< an estimate exists (at least one face lit, good currents)
  Eigen::Vector3d sun_S;   ///< [-] recovered unit sun vector in S (eq. 9)
  Eigen::Vector3d w_B;     ///< [rad/s] measured body rate
};

/// The controller's memory between cycles (one per run).
struct ControllerState {
  Mode mode = Mode::kRateDamping;
  double search_s = 0.0;  ///< [s] time in the current search (for the axis switch)
  /// [s] search time since the Sun was last found (sun_confirm_s) or the last retry: the bound
  double search_spent_s = 0.0;
  double wait_s = 0.0;  ///< [s] time in wait since the Sun was last found or the last retry
  long sun_cycles = 0;  ///< cycles in a row with a reading
  std::array<int, 3> firing{0, 0, 0};  ///< sign of the couple firing on each axis, 0 if none
  /// What the fault management has found (docs/faults.md, "Detection and isolation"); the
  /// controller allocates around it. Bit k set: thruster k's valve is closed, never fired.
  std::uint32_t closed_thrusters = 0;
  /// [-] Each signed axis group's believed effectiveness, +X −X +Y −Y +Z −Z: its torque is
  /// taken as group_torque × this (a weak or dead thruster found), so on-times lengthen.
  std::array<double, 6> group_gain{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
};

struct ControlOutput {
  Mode mode;
  double alpha_c_rad = 0.0;           ///< [rad] eq. (12) from the estimate (0 if none)
  std::array<double, 3> on_time_s{};  ///< [s] per axis, from the cycle's start
  std::array<int, 3> sign{};          ///< +1, −1 or 0 per axis
  std::uint32_t closed_thrusters = 0;  ///< ControllerState's, for Pulses: never fired
};

/// The control law of one spacecraft: immutable once built, so one instance serves every run
/// and thread. It owns what it uses (its copy of the thruster set), so nothing it was built
/// from needs to outlive it.
class CsoController {
 public:
  /// Validates the parameters; gains come from the body's diagonal inertia; `mount` is where
  /// the sensor whose estimates Step receives sits.
  CsoController(const ControllerParams& params, const sensor::SensorMount& mount,
                const dynamics::RigidBody& body, dynamics::ThrusterSet thrusters);

  const ControllerParams& params() const { return params_; }
  const Eigen::Matrix3d& R_BS() const { return R_BS_; }
  const dynamics::ThrusterSet& thrusters() const { return thrusters_; }
  /// The most pulses one cycle's output gives: the number of thrusters (each thruster is in
  /// at most one signed-axis group, ThrusterSet). A `pulses` buffer of this size never drops one.
  std::size_t pulse_capacity() const { return static_cast<std::size_t>(thrusters_.size()); }

  /// One control cycle. Pure but for `state`; allocation-free.
  ControlOutput Step(const ControlInput& input, ControllerState* state) const;

  /// The thruster pulses of `output`, written to the front of `pulses`, but none for a thruster
  /// whose valve is closed (ControlOutput::closed_thrusters); returns how many.
  /// Throws std::length_error when `pulses` holds fewer than pulse_capacity(), before writing:
  /// a pulse is never dropped. Allocation-free.
  int Pulses(const ControlOutput& output, std::span<dynamics::Pulse> pulses) const;

 private:
  ControllerParams params_;
  Eigen::Matrix3d R_BS_;
  dynamics::ThrusterSet thrusters_;
  Eigen::Vector3d kd_;            // [N·m·s] per axis
  double rate_gain_;              // [1/s] K_p / K_d
  Eigen::Vector3d search_B_;      // unit
  Eigen::Vector3d search_alt_B_;  // unit: boresight × search axis
  double search_turn_s_;          // [s] time on one axis before switching
  double search_limit_s_;         // [s] time of one bounded search
  long confirm_cycles_;           // cycles in a row of readings that find the Sun

  Mode DarkMode(ControllerState* state) const;
};

}  // namespace heliotrope::control

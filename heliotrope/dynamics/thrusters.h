#pragma once
/// Reaction-control thrusters (docs/specification.md §4; the paper's "small-thrust engines") and the
/// propagation of the rigid body through a control cycle with exact pulse edges.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "heliotrope/dynamics/rigid_body.h"

namespace heliotrope::dynamics {

/// Standard gravity, for fuel from specific impulse. [m/s²]
inline constexpr double kStandardGravity = 9.80665;

struct Thruster {
  Eigen::Vector3d position_B;   ///< [m] point of application, body frame, from the centre of mass
  Eigen::Vector3d direction_B;  ///< [-] unit direction of the force on the body
  double thrust_n;              ///< [N] thrust when on, > 0
  double min_on_time_s;         ///< [s] shortest pulse it can give, ≥ 0
  double isp_s;                 ///< [s] specific impulse, > 0
};

/// The default layout: 12 thrusters in six pure couples giving ± torque about each body
/// axis; each `thrust_n` on a `lever_arm_m` arm (a couple gives 2·thrust·arm).
std::vector<Thruster> CouplesLayout(double thrust_n, double lever_arm_m, double min_on_time_s,
                                    double isp_s);

/// The most thrusters a set may have (the per-cycle path uses fixed-size arrays).
inline constexpr int kMaxThrusters = 24;

/// [m] The farthest a thruster may sit from the body origin, per coordinate; [N] the largest
/// thrust. Far beyond any attitude thruster; they keep every torque and rate finite.
inline constexpr double kMaxThrusterPositionM = 1e3;
inline constexpr double kMaxThrustN = 1e6;

/// A validated set of thrusters with, for each signed body axis, the group that gives torque
/// about it. Immutable.
class ThrusterSet {
 public:
  /// Throws ParameterError ("thrusters") when the list is empty or longer than kMaxThrusters,
  /// a value is out of range, or some signed axis has no thruster whose torque points within
  /// 25° of it.
  explicit ThrusterSet(std::vector<Thruster> thrusters);

  const std::vector<Thruster>& thrusters() const { return thrusters_; }
  int size() const { return static_cast<int>(thrusters_.size()); }
  /// [N·m] body torque of thruster k when on: r × F.
  const Eigen::Vector3d& torque(int k) const { return torques_[static_cast<std::size_t>(k)]; }
  /// [kg/s] propellant flow of thruster k when on: F / (Isp g0).
  double mass_flow(int k) const { return mass_flows_[static_cast<std::size_t>(k)]; }
  /// Thrusters of the group for axis (0, 1, 2) and sign (+1 → index 0, −1 → index 1).
  std::span<const int> group(int axis, int sign) const;
  /// [N·m] torque of the whole group along its axis (positive).
  double group_torque(int axis, int sign) const {
    return group_torque_[static_cast<std::size_t>(GroupIndex(axis, sign))];
  }
  /// [N·m] the same with the thrusters whose bit is set in `closed` (bit k: thruster k) left
  /// out: what the group still gives with their valves closed; 0 when none is left.
  double group_torque(int axis, int sign, std::uint32_t closed) const;
  /// [s] the group's minimum on-time (the largest of its thrusters').
  double group_min_on_time(int axis, int sign) const {
    return group_min_on_[static_cast<std::size_t>(GroupIndex(axis, sign))];
  }

 private:
  static int GroupIndex(int axis, int sign) { return 2 * axis + (sign > 0 ? 0 : 1); }
  std::vector<Thruster> thrusters_;
  std::vector<Eigen::Vector3d> torques_;
  std::vector<double> mass_flows_;
  std::array<std::vector<int>, 6> groups_;
  std::array<double, 6> group_torque_{};
  std::array<double, 6> group_min_on_{};
};

/// One thruster on over [start_s, end_s] of a cycle (times from the cycle's start).
struct Pulse {
  int thruster;
  double start_s;
  double end_s;
  double gain = 1.0;  ///< [-] the thrust's factor (1; an injected fault's, fault.h)
};

/// The most pulses one cycle may hold: one per thruster (a thruster fires at most once a
/// cycle), so a set that ThrusterSet accepts never overflows it.
inline constexpr int kMaxPulses = kMaxThrusters;

/// Running totals of thruster use.
struct ThrusterTally {
  double fuel_kg = 0.0;      ///< [kg] propellant used
  long pulses = 0;           ///< thruster firings (a couple firing counts two)
  double impulse_n_s = 0.0;  ///< [N·s] Σ thrust · on-time
};

/// Propagates `state` over a cycle of span_s with integration steps of step_s (the span need
/// not be a multiple; the last step is shorter), splitting every step at each pulse edge so
/// that no torque is smeared. `disturbance_B` [N·m] is added throughout. Adds the pulses'
/// fuel, count and impulse to `tally`. Pulses must lie in [0, span_s]; more than kMaxPulses
/// throw std::length_error (none is ever dropped). Allocation-free.
BodyState PropagateCycle(const RigidBody& body, const ThrusterSet& thrusters,
                         const BodyState& state, std::span<const Pulse> pulses, double span_s,
                         double step_s, const Eigen::Vector3d& disturbance_B, ThrusterTally* tally);

}  // namespace heliotrope::dynamics

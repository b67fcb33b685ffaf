#pragma once
/// Injected faults (docs/faults.md): a cell, a thruster or the gyro that breaks at a given
/// time, for a given duration or to the end of the run. The plant obeys them; the flight
/// software is not told (it may find them: docs/faults.md, "Detection").
///
/// A fault acts from the first control cycle that starts at or after start_s to the last
/// that starts before start_s + duration_s: the sensor and the gyro are read, and the
/// thrusters commanded, once a cycle.
///
/// The functions that apply faults are pure and allocation-free; noise draws come in as
/// arguments, like the sensor's and the gyro's (sensor_errors.h, gyro.h).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::fault {

enum class Component : std::uint8_t { kCell, kThruster, kGyro };

enum class Kind : std::uint8_t {
  kDead,      ///< cell: reads 0
  kStuck,     ///< cell: reads value · I_max; gyro: the output frozen at its last sample
  kStuckMax,  ///< cell: reads I_max
  kScale,     ///< cell: its current times value (before the sensor's errors); thruster: its
              ///< thrust (torque and fuel) times value
  kNoisy,     ///< cell: extra white noise σ = value · I_max (before the sensor's errors);
              ///< gyro: extra white noise σ = value [rad/s] per sample
  kStuckOff,  ///< thruster: never fires
  kStuckOn,   ///< thruster: fires through every cycle (its fuel counted)
  kBiasStep,  ///< gyro: the output jumps by value [rad/s]
};

/// One fault. `index`: cell 1..4, thruster 1..N (in the order of the thruster list), gyro
/// axis 1..3 or 0 for all three. `value` in SI: × I_max for cells, a gain for a thruster's
/// scale, rad/s for the gyro (the configuration writes deg/s).
struct Fault {
  Component component = Component::kCell;
  int index = 1;
  Kind kind = Kind::kDead;
  double start_s = 0.0;                                           ///< [s]
  double duration_s = std::numeric_limits<double>::infinity();   ///< [s] infinite: to the end
  double value = 0.0;

  /// True for a cycle starting at t_s.
  bool ActiveAt(double t_s) const { return t_s >= start_s && t_s - start_s < duration_s; }
};

/// "cell", "thruster", "gyro".
std::string_view ComponentName(Component component);
/// "dead", "stuck", "stuck_max", "scale", "noisy", "stuck_off", "stuck_on", "bias_step".
std::string_view KindName(Kind kind);
/// The component named `name`, or none.
std::optional<Component> ParseComponent(std::string_view name);
/// The kind named `name` that `component` can have, or none.
std::optional<Kind> ParseKind(Component component, std::string_view name);
/// The kinds `component` can have, in the order of Kind.
std::span<const Kind> KindsOf(Component component);
/// Whether the kind takes a value (stuck for a cell, scale, noisy, bias_step).
bool TakesValue(Component component, Kind kind);

/// A fault class as written in dispersion.fault_kinds and in summaries: "cell:stuck".
struct FaultClass {
  Component component;
  Kind kind;
};
std::string ClassName(const FaultClass& fault_class);
/// "cell:stuck" → its class, or none (an unknown component, or a kind it cannot have).
std::optional<FaultClass> ParseClass(std::string_view name);
/// Every class, cells first, then thrusters, then the gyro.
std::vector<FaultClass> AllClasses();

/// Throws ParameterError ("faults[i].FIELD" is the caller's to name: here "index", "value",
/// "start_s", "duration_s") unless the index exists (`n_thrusters` thrusters), the times are
/// in [0, max_time_s] and the duration > 0 (or infinite), and the value is in the kind's
/// range: a stuck cell in [0, 1]; a cell's or thruster's gain in [0, 10]; a cell's noise σ in
/// [0, 1]; the gyro's noise σ in [0, 2π] rad/s, its bias step in [−2π, 2π] rad/s; 0 for a
/// kind without a value.
void ValidateFault(const Fault& fault, int n_thrusters, double max_time_s);

/// "cell2:stuck@35.2" (the start in seconds, shortest form), with "+D" for a finite duration
/// of D seconds: "thruster3:stuck_on@10+5".
std::string Label(const Fault& fault);
/// The labels of `faults` joined by ';', or "none".
std::string Labels(std::span<const Fault> faults);
/// The fault of a label as Label writes it (its value is not in the label: 0), or none when
/// it is not one.
std::optional<Fault> ParseLabel(std::string_view label);
/// The faults of `labels` as Labels writes them ("none": no fault), or none when a label is
/// not one.
std::optional<std::vector<Fault>> ParseLabels(std::string_view labels);

// ---- Applying them (once a cycle, at the cycle's start t_s) --------------------------------

/// Cells' scale and noisy faults: on what the cells give, before the sensor's errors. One
/// standard-normal draw per face in `standard_normal` (only a noisy face's is used).
void ApplyCellFaultsAtCell(std::span<const Fault> faults, double t_s, double i_max,
                           const std::array<double, 4>& standard_normal,
                           sensor::Currents* currents);
/// Cells' dead and stuck faults: the channel's reading replaced, after the sensor's errors.
void ApplyCellFaultsAtOutput(std::span<const Fault> faults, double t_s, double i_max,
                             sensor::Currents* currents);
/// True when a noisy cell fault is active at t_s (so its draws are due).
bool NoisyCellActive(std::span<const Fault> faults, double t_s);

/// The gyro's faults on its new sample `w_new` (rad/s): a stuck axis keeps `w_held`, the
/// previous output; a bias step adds its value; a noisy axis adds value · its draw.
Eigen::Vector3d ApplyGyroFaults(std::span<const Fault> faults, double t_s,
                                const Eigen::Vector3d& w_held, const Eigen::Vector3d& w_new,
                                const Eigen::Vector3d& standard_normal);
/// True when a noisy gyro fault is active at t_s.
bool NoisyGyroActive(std::span<const Fault> faults, double t_s);

/// The thrusters' faults on a cycle of `period_s`'s pulses (the front `*n_pulses` of
/// `pulses`): a stuck-off thruster's pulse removed, a stuck-on thruster's replaced by one
/// through the whole cycle (added when it was not commanded), a scaled thruster's gain set.
/// At most one pulse per thruster before and after, so the buffer never overflows.
void ApplyThrusterFaults(std::span<const Fault> faults, double t_s, double period_s,
                         std::span<dynamics::Pulse, dynamics::kMaxPulses> pulses, int* n_pulses);

/// Which components the faults touch, for the per-cycle paths to skip what has none.
struct FaultSummary {
  bool cells = false, cells_noisy = false, gyro = false, gyro_noisy = false, thrusters = false;
};
FaultSummary Summarize(std::span<const Fault> faults);

}  // namespace heliotrope::fault

#pragma once
/// Fault detection, isolation and recovery on board (docs/faults.md, "Detection and isolation
/// on board"): three monitors that the flight software runs every control cycle from what it
/// has — the four currents, its own estimate, the gyro's rates and its own thruster commands,
/// never the truth — and what it does about what they find:
///
/// - cells: two tests name suspects. The track: the last good Sun fix, carried by the gyro,
///   predicts the four currents; a single cell far from its prediction while the other three
///   agree is suspected (a dead cell that reads like a dark one, and so leaves a reading some
///   other direction explains, shows here). The consistency: a reading that no Sun direction
///   explains (the model's `inconsistent`) names the cells whose exclusion leaves the other
///   three consistent (estimation::CellIsolator). The suspects of successive readings are
///   intersected, and when several remain, the one whose three-cell estimate lies where the
///   gyro carried the last good fix is kept. That cell is excluded: the estimators go on with
///   three;
/// - thrusters: the angular momentum the gyro sees change over a window, against what the
///   commands (and the gyroscopic torque) explain, with the body's believed inertia. A torque
///   no command explains that matches one thruster's is a stuck-on thruster: with closable
///   valves each candidate's valve is closed in turn for a test and kept closed when the torque
///   goes; a torque missing from a commanded group is a weak or dead thruster: the group's
///   believed effectiveness drops so its on-times lengthen (the couples' pair cannot be told
///   apart: both give the same torque);
/// - gyro: the Sun's motion in the sensor against the gyro's: over a window (fixes within α_gr
///   of the boresight, the same faces lit at both ends) the last fix,
///   turned by the gyro's rates, must land on the new fix. When it does not, the gyro is
///   replaced by rates from successive Sun fixes, which see only the two axes across the Sun
///   line (first, while a bias explains it, the gyro is kept and the bias across the Sun
///   line, measured from the miss, subtracted); the rate the fixes give belongs to the
///   middle of their window, and the commands since then (their torque over the believed
///   inertia) carry it to the present, as they carry it through cycles without a pair of
///   fixes. About the Sun line only the commands are known.
///
/// Pure and deterministic; Update allocates nothing. The run's memory is FdirState.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/estimation/cell_isolation.h"
#include "heliotrope/estimation/sun_estimate.h"
#include "heliotrope/fault/fault.h"

namespace heliotrope::fault {

/// The monitors' settings (the [fdir] keys; docs/faults.md gives their false-alarm behaviour).
struct FdirParams {
  bool enabled = true;  ///< false: no monitor runs, nothing is ever excluded
  /// Readings in a row that name suspects (off the track, or inconsistent) before a cell is
  /// suspected
  int cell_confirm = 5;
  /// [s] the track: the last good fix predicts the currents for this long after it was taken
  double cell_track_age_s = 10.0;
  /// [rad] the largest angle between a suspect's three-cell estimate and where the gyro carried
  /// the last good fix, for that suspect to be the one excluded
  double cell_track_rad = 0.08726646259971647;  // 5°
  /// [rad] a fix (for the cell track and the gyro check) whose estimate lies farther than
  /// this from the lit faces' scale-free direction is not a good fix: a dimmed Sun fitted at
  /// full light (a penumbra read as a grazing Sun)
  double fix_scale_free_rad = 0.03490658503988659;  // 2°
  /// [× I_max] a cell whose reading misses what the sensor model gives at the predicted Sun
  /// by more than this, while the other three miss by less than half of it, is suspected
  double cell_miss = 0.15;
  double thruster_window_s = 1.0;      ///< [s] the momentum balance's window
  double thruster_threshold_n_m = 1.0;  ///< [N·m] unexplained torque, window average, beyond...
  double thruster_relative = 0.2;  ///< [-] ... plus this fraction of the commanded torque's
  /// [s] the balance beyond its threshold this long past a full window before a decision
  double thruster_confirm_s = 0.5;
  bool valves_closable = true;  ///< the design can close one thruster's valve
  double valve_test_s = 2.0;    ///< [s] how long each candidate's valve stays closed for a test
  double gyro_window_s = 5.0;   ///< [s] the Sun fixes compared
  /// [× I_max] the gyro's fixes: every face reads above this (a dark face reads its bias and
  /// noise, so "non-zero" is not "lit"; with two faces truly lit the direction is loose)
  double gyro_fix_min_current = 0.05;
  double gyro_threshold_rad_s = 0.003490658503988659;  ///< [rad/s] 0.2°/s across the Sun line
  double gyro_confirm_s = 2.0;      ///< [s] the disagreement beyond its threshold this long
  double sun_rate_window_s = 2.0;   ///< [s] the fixes a replacement rate is differenced over
};

/// The most cycles a window spans (the windows' ring buffers are fixed).
inline constexpr int kMaxFdirWindow = 256;

/// Throws ParameterError naming the member unless every value is in its range (the [fdir]
/// rows of sim::Parameters()), the gyro windows span 1 … kMaxFdirWindow control cycles of
/// `period_s`, the thruster window 1 … kMaxFdirWindow gyro samples of `gyro_period_s`, and a
/// valve test outlasts the thruster window by a sample.
void ValidateFdirParams(const FdirParams& params, double period_s, double gyro_period_s);

/// What the monitors found, one per decision: a component suspected at `detected_s`, and,
/// when they could tell, which one (`index` as Fault's, 0 when not told) and that they
/// isolated it.
struct FdirEvent {
  Component component = Component::kCell;
  int index = 0;
  double detected_s = 0.0;
  bool isolated = false;
};
inline constexpr int kMaxFdirEvents = 8;

/// The FDIR's state word, for the trace (FdirStateText).
enum FdirFlag : std::uint16_t {
  kCellSuspect = 1U << 0,      ///< inconsistent readings counted, none excluded yet
  kCellExcluded = 1U << 1,     ///< a cell excluded (FdirState::excluded_face)
  kThrusterSuspect = 1U << 2,  ///< the momentum balance beyond its threshold
  kValveTest = 1U << 3,        ///< a candidate's valve closed for a test
  kThrusterClosed = 1U << 4,   ///< a thruster's valve closed for good
  kGroupDegraded = 1U << 5,    ///< a group's believed effectiveness below 1
  kGyroSuspect = 1U << 6,      ///< the gyro disagrees with the Sun
  kGyroReplaced = 1U << 7,     ///< rates from the Sun fixes instead of the gyro
  kGyroCorrected = 1U << 8,    ///< the gyro's rates less a bias the Sun fixes measured
};

/// Corrections of a gyro bias before the gyro is replaced: a bias step is corrected (and
/// a step that begins inside a window needs a second look); a gyro that needs more is not
/// biased but broken.
inline constexpr int kMaxGyroCorrections = 3;

/// One run's FDIR memory. Fixed size.
struct FdirState {
  FdirState() { dw_cmd_S.fill(Eigen::Vector3d::Zero()); }

  std::uint16_t flags = 0;
  int excluded_face = -1;  ///< the cell left out (0…3), -1 none
  std::uint32_t closed = 0;  ///< bit k: thruster k's valve closed (for good or for a test)
  std::array<double, 6> group_gain{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};  ///< as ControllerState's
  std::array<FdirEvent, kMaxFdirEvents> events{};
  int n_events = 0;

  // cells
  int cell_count = 0;
  std::uint8_t cell_mask = 0xF;  ///< the suspects' intersection

  // The gyro-integrated frame (S relative to an inertial frame), its ring of the last fixes.
  Eigen::Quaterniond q{1.0, 0.0, 0.0, 0.0};
  struct Fix {
    Eigen::Quaterniond q{1.0, 0.0, 0.0, 0.0};
    Eigen::Vector3d s_S = Eigen::Vector3d::UnitX();
    bool valid = false;
    std::uint8_t lit = 0;  ///< bit n: face n reads above gyro_fix_min_current
  };
  std::array<Fix, kMaxFdirWindow> fixes{};
  long cycles = 0;               ///< cycles seen
  bool have_good_fix = false;    ///< the last good fix, for the cell monitor
  Fix good_fix;
  double good_fix_s = 0.0;       ///< [s] when it was taken
  int gyro_over = 0;             ///< cycles in a row beyond the gyro threshold
  /// [rad/s] in S, across the Sun line: the gyro's bias as the fixes measured it (subtracted)
  Eigen::Vector3d gyro_bias_S = Eigen::Vector3d::Zero();
  int gyro_corrections = 0;
  long gyro_corrected_cycle = -1;  ///< the cycle of the last correction (older fixes: stale)
  Eigen::Vector3d sun_rate_S = Eigen::Vector3d::Zero();  ///< [rad/s] the replacement rate
  long sun_rate_cycle = 0;  ///< the cycle it was last measured in
  /// [rad/s] per cycle, in S: the rate change the commands of that cycle give (the believed
  /// inertia), which carries the fixes' rate, measured at the middle of its window, to now
  /// (Eigen leaves a default-constructed vector unset: FdirState() zeroes the ring.)
  std::array<Eigen::Vector3d, kMaxFdirWindow> dw_cmd_S;

  // thrusters: rings of the measured rate and of the cycle's predicted momentum change
  struct Balance {
    Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
    Eigen::Vector3d dh_pred = Eigen::Vector3d::Zero();  ///< [N·m·s] over the cycle before
    std::array<double, 6> group_h{};  ///< [N·m·s] each group's commanded momentum, along its axis
    double dt_s = 0.0;                ///< [s] since the sample before
  };
  std::array<Balance, kMaxFdirWindow> balance{};
  long balance_n = 0;  ///< samples pushed since the balance last restarted
  Balance pending;     ///< what the cycles since the last sample add (w_B: that sample's)
  int thruster_over = 0;
  Eigen::Vector3d known_torque_B = Eigen::Vector3d::Zero();  ///< [N·m] a stuck-on one left on
  // The valve test: candidates in order, the one under test, when it started.
  std::array<int, dynamics::kMaxThrusters> candidates{};
  int n_candidates = 0;
  int testing = -1;  ///< index into candidates, -1 none
  double test_start_s = 0.0;
  Eigen::Vector3d test_residual = Eigen::Vector3d::Zero();  ///< [N·m] the torque that began it
};

/// What the flight software knows of its own spacecraft, fixed for a run: the thrusters it
/// believes it has, the inertia it believes, the control period, the cell isolation.
struct FdirModel {
  FdirParams params;
  const dynamics::ThrusterSet* thrusters = nullptr;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d inertia_inv = Eigen::Matrix3d::Identity();  ///< derived: its inverse
  double cos_alpha_gr = 0.5;  ///< derived: cos α_gr of the sensor (the gyro check's fixes)
  Eigen::Matrix3d R_BS = Eigen::Matrix3d::Identity();
  double period_s = 0.1;       ///< [s] the control cycle
  double gyro_period_s = 0.1;  ///< [s] the gyro's sample period
  const estimation::CellIsolator* isolator = nullptr;
  const sensor::PyramidSensor* sensor = nullptr;  ///< the nominal sensor (the track's currents)
  bool estimator_fits_model = true;  ///< the estimator says `inconsistent` itself
  // Derived: the thruster windows in gyro samples, the gyro's in control cycles; each
  // thruster's group (GroupIndex order, -1 none).
  int thruster_window = 10, thruster_confirm = 5, gyro_window = 50, gyro_confirm = 10,
      sun_rate_window = 20;
  std::array<int, dynamics::kMaxThrusters> group_of{};
  /// Fills the derived members from params and period_s (validates: ValidateFdirParams).
  void Derive();
};

/// The rate the flight software uses in S: the gyro's, or its replacement once the gyro is
/// found faulty.
Eigen::Vector3d RateToUse(const FdirState& state, const Eigen::Vector3d& w_gyro_S);
/// False once the gyro is replaced and no pair of fixes has measured the rate within two
/// sun-rate windows (the Sun out of view, or too near the field's edge): the rates are
/// unknown then, and the flight software fires no thruster until they are known again.
bool RateKnown(const FdirModel& model, const FdirState& state);

/// After the estimator, every cycle: the cell and gyro monitors. `currents` as the estimator
/// read them, `estimate` its answer, `w_gyro_S` the gyro's rate in S [rad/s].
void MonitorSensors(const FdirModel& model, double t_s, const sensor::Currents& currents,
                    const estimation::SunEstimate& estimate, const Eigen::Vector3d& w_gyro_S,
                    FdirState* state);

/// After the controller, every cycle: the thruster monitor, with this cycle's gyro sample
/// `w_gyro_B` [rad/s] (`sampled`: a new one this cycle) and the pulses the controller
/// commanded in the cycle before (front n of `commanded`).
void MonitorThrusters(const FdirModel& model, double t_s, bool sampled,
                      const Eigen::Vector3d& w_gyro_B, std::span<const dynamics::Pulse> commanded,
                      FdirState* state);

/// "ok", or the flags' names joined by '+' ("cell2_excluded+gyro_replaced"): the trace's
/// `fdir` column.
std::string FdirStateText(std::uint16_t flags, int excluded_face, std::uint32_t closed,
                          int testing_thruster);

/// What the FDIR decided, as cases.csv's `detected` column writes it: "none", or one label per
/// event joined by ';': the component, its number when isolated ("?" when it was not told:
/// "thruster?"; the gyro, corrected or replaced as a whole, has none), '@' and the time [s]:
/// "cell2@35.3", "thruster?@41.2;gyro@90".
std::string DetectionLabels(std::span<const FdirEvent> events);
/// The events of such a text (index 0 where not isolated, and for the gyro), or nothing
/// when it is not one.
std::optional<std::vector<FdirEvent>> ParseDetectionLabels(std::string_view text);

/// The detection of each injected fault: the first event on its component at or after its
/// start; `isolated` when that event named the fault's part (for the gyro, the gyro
/// corrected or replaced).
struct FaultDetection {
  Fault fault;
  bool detected = false;
  double detected_s = 0.0;
  bool isolated = false;
};
std::vector<FaultDetection> MatchDetections(std::span<const Fault> faults,
                                            std::span<const FdirEvent> events);

}  // namespace heliotrope::fault

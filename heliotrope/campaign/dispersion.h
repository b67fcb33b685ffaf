#pragma once
/// The campaign's cases (docs/specification.md §6): case k of a campaign with seed S is the base scenario with
/// a random attitude, rate and dispersed parameters drawn from a generator seeded by
/// (S, k) alone, so a case reruns by itself and results do not depend on threads or ranks.

#include <cstdint>
#include <string>
#include <vector>

#include "heliotrope/sim/simulation.h"

namespace heliotrope::campaign {

/// Spreads, 1σ unless said otherwise. Angles in radians inside; the config keys are in deg.
struct DispersionParams {
  bool enabled = true;  ///< false: only attitude and rate are drawn
  double rate_max_rad_s =
      0.017453292519943295;          ///< [rad/s] initial rate uniform in ± this per axis (1°/s)
  double sensor_scale_sigma = 0.01;  ///< [-] per-face scale-factor error
  double sensor_bias_sigma = 0.002;  ///< [× I_max] per-face bias
  double sensor_noise_max = 0.002;   ///< [× I_max] noise σ uniform in [0, this]
  int adc_bits_min = 10;             ///< ADC bits uniform in [min, max]; 0 0: no ADC
  int adc_bits_max = 14;
  double dark_threshold = 0.01;  ///< [× I_max] readings below read 0 (not drawn)
  double sensor_misalignment_sigma_rad = 0.003490658503988659;  ///< [rad] per axis (0.2°)
  double gyro_bias_sigma_rad_s = 4.84813681109536e-6;           ///< [rad/s] per axis (1°/h)
  double gyro_arw_max_rad_sqrt_s =
      1.454441043328608e-5;     ///< [rad/√s] uniform in [0, this] (0.05°/√h)
  double inertia_sigma = 0.05;  ///< [-] relative, each principal moment
  double thrust_sigma = 0.03;   ///< [-] relative, each thruster
  double thruster_misalignment_sigma_rad =
      0.008726646259971648;  ///< [rad] per thruster direction (0.5°)
  /// With an orbit (orbit.central_body not "none"): the true anomaly at the epoch uniform in
  /// [0, 2π), for a circular orbit a uniform argument of latitude. Ignored without an orbit.
  bool orbit_phase = true;
  /// [s] With an orbit: the run's start (orbit.epoch_offset_s) uniform in [0, this] after
  /// orbit.epoch_utc, so that the Sun's angle to the orbit plane varies. Ignored without one.
  double epoch_window_s = 0.0;
  /// [-] The probability that a case has one injected fault (docs/faults.md, "In a
  /// campaign"); 0: none, and nothing drawn changes
  double fault_probability = 0.0;
  /// The fault classes to draw from, "cell:dead", ..., as fault::ClassName writes them; each
  /// faulty case picks one uniformly
  std::vector<std::string> fault_kinds = DefaultFaultKinds();
  /// [s] the fault's start uniform in [min, max], rounded to 0.1 s
  double fault_start_min_s = 0.0;
  double fault_start_max_s = 300.0;

  /// Every fault class (fault::AllClasses).
  static std::vector<std::string> DefaultFaultKinds();
};

/// Throws ParameterError naming the member, with its value and range in SI, unless every
/// spread is in the range of its row of sim::Parameters(): finite and >= 0, with: rate_max
/// at most sim::kMaxRateRadS; sensor_scale_sigma and inertia_sigma below 0.3; sensor bias and
/// noise at most 1 I_max; dark_threshold below 1 I_max; the sensor's misalignment at most
/// 180 deg, the thrusters' at most 30 deg (above about 5 deg some cases lose every thruster
/// within 25 deg of an axis, and fail with that reason); 0 <= bits min <= max <= 24; the
/// epoch window at most 3,653 days (dispersion.epoch_window_days; epoch_window_s at most
/// 315,619,200 s, about ten years); the fault probability in [0, 1], every fault kind a
/// class fault::ParseClass reads (none twice, at least one), the start window within
/// [0, sim::kMaxTimeS] with min <= max.
void ValidateDispersion(const DispersionParams& params);

/// [× I_max] The consistency tolerance (sim::Scenario::consistency_tolerance) for readings of a
/// sensor dispersed by `params`: `base` plus 3σ of bias and scale, 3 × the largest noise σ and
/// one step of the coarsest ADC (0.001 + 3·(0.002 + 0.01 + 0.002) + 1/1023 = 0.04398 by
/// default); `base` alone when the dispersions are off. Every case of a campaign has it.
double DispersedConsistencyTolerance(double base, const DispersionParams& params);

/// The seed of case k: MixSeed(campaign seed, k).
std::uint64_t CaseSeed(std::uint64_t campaign_seed, long case_index);

/// Case k: `base` with q_NB uniform over rotations, ω uniform in ±rate_max per axis, and
/// (when enabled) the dispersed sensor, gyro, inertia and thrusters; its own run seed. With an
/// orbit, also (enabled or not) its phase and start (orbit_phase, epoch_window_s), from a
/// stream of their own (MixSeed(case seed, 2)): every other draw is the same as without an
/// orbit, and without one nothing more is drawn. Its fault (fault_probability) from a stream
/// of its own too (MixSeed(case seed, 3)), always drawn in full, so that the probability and
/// the kinds change which cases have a fault and nothing else: for a given fault class, case
/// k's component, start and value are the same at every probability.
sim::Scenario MakeCase(const sim::Scenario& base, const DispersionParams& dispersion,
                       std::uint64_t campaign_seed, long case_index);

}  // namespace heliotrope::campaign

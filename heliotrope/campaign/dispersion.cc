#include "heliotrope/campaign/dispersion.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/fault/fault.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/random.h"
#include "heliotrope/sim/parameters.h"

namespace heliotrope::campaign {

std::vector<std::string> DispersionParams::DefaultFaultKinds() {
  std::vector<std::string> names;
  for (const fault::FaultClass& c : fault::AllClasses()) names.push_back(fault::ClassName(c));
  return names;
}

void ValidateDispersion(const DispersionParams& p) {
  // A couple's torque turns by the thrusters' misalignment; the thruster groups need it within
  // 25 deg. Above about 5 deg some cases lose an axis: they are recorded as failed with that
  // reason (hence the 30 deg limit of the table's row).
  sim::CheckRanges(sim::Group::kDispersion, &p);
  if (p.adc_bits_max < p.adc_bits_min || p.adc_bits_max > 24) {
    throw ParameterError("adc_bits_max", fmt::format("{}", p.adc_bits_max),
                         fmt::format("an integer adc_bits_min..24 ({}..24)", p.adc_bits_min));
  }
  if (!(p.fault_start_max_s >= p.fault_start_min_s)) {
    throw ParameterError("fault_start_max_s", fmt::format("{}", p.fault_start_max_s),
                         fmt::format("at least fault_start_min_s ({})", p.fault_start_min_s));
  }
  const auto fail_kinds = [&](const std::string& why) {
    throw ParameterError("fault_kinds", fmt::format("[\"{}\"]", fmt::join(p.fault_kinds, "\", \"")),
                         why);
  };
  if (p.fault_kinds.empty()) fail_kinds("at least one fault class, e.g. [\"cell:dead\"]");
  for (std::size_t i = 0; i < p.fault_kinds.size(); ++i) {
    if (!fault::ParseClass(p.fault_kinds[i])) {
      fail_kinds(fmt::format("fault classes \"component:kind\"; \"{}\" is none of {}",
                             p.fault_kinds[i], fmt::join(DispersionParams::DefaultFaultKinds(), ", ")));
    }
    if (std::find(p.fault_kinds.begin(), p.fault_kinds.begin() + static_cast<long>(i),
                  p.fault_kinds[i]) != p.fault_kinds.begin() + static_cast<long>(i)) {
      fail_kinds(fmt::format("each class once; \"{}\" is given twice", p.fault_kinds[i]));
    }
  }
}

double DispersedConsistencyTolerance(double base, const DispersionParams& d) {
  if (!d.enabled) return base;
  // The consistency test must allow for the sensor's specified errors (3σ bias and scale, 3×
  // the largest noise σ, one step of the coarsest ADC), or noise alone would trip it; it
  // still rejects the gross two-face errors, whose currents differ by tenths of I_max.
  return base + 3.0 * (d.sensor_bias_sigma + d.sensor_scale_sigma + d.sensor_noise_max) +
         (d.adc_bits_min > 0 ? 1.0 / (std::ldexp(1.0, d.adc_bits_min) - 1.0) : 0.0);
}

std::uint64_t CaseSeed(std::uint64_t campaign_seed, long case_index) {
  return MixSeed(campaign_seed, static_cast<std::uint64_t>(case_index));
}

namespace {

// A small rotation with a normal rotation vector of σ per axis.
Eigen::Matrix3d SmallRotation(Rng& rng, double sigma) {
  const Eigen::Vector3d v = sigma * rng.Normal3();
  const double angle = v.norm();
  return angle > 0.0 ? Eigen::AngleAxisd(angle, v / angle).toRotationMatrix()
                     : Eigen::Matrix3d::Identity();
}

// The sensor, gyro, inertia and thruster dispersions, in their fixed order.
void DisperseHardware(sim::Scenario& s, const sim::Scenario& base, const DispersionParams& d,
                      Rng& rng) {
  // The controller keeps the nominal model: it does not know the dispersed truth.
  s.model_inertia_kg_m2 = base.inertia_kg_m2;
  s.model_thrusters = base.thrusters;

  const double i_max = s.sensor.i_max;
  for (int n = 0; n < 4; ++n) {
    // A face keeps a tenth of its gain at least (sensor_scale_sigma < 0.3 makes this rare).
    s.sensor_errors.scale[static_cast<std::size_t>(n)] =
        std::max(-0.9, d.sensor_scale_sigma * rng.Normal());
    s.sensor_errors.bias[static_cast<std::size_t>(n)] = d.sensor_bias_sigma * i_max * rng.Normal();
  }
  s.sensor_errors.noise_sigma = rng.Uniform(0.0, d.sensor_noise_max) * i_max;
  s.sensor_errors.adc_bits = rng.UniformInt(d.adc_bits_min, d.adc_bits_max);
  s.sensor_errors.dark_threshold = d.dark_threshold * i_max;
  s.sensor_misalignment_rad = d.sensor_misalignment_sigma_rad * rng.Normal3();
  s.consistency_tolerance = DispersedConsistencyTolerance(base.consistency_tolerance, d);

  s.gyro.bias_rad_s = d.gyro_bias_sigma_rad_s * rng.Normal3();
  s.gyro.arw_rad_sqrt_s = rng.Uniform(0.0, d.gyro_arw_max_rad_sqrt_s);

  // Principal moments scaled in the body axes (the products of inertia stay as they are).
  for (int i = 0; i < 3; ++i) {
    const double scale = std::max(0.1, 1.0 + d.inertia_sigma * rng.Normal());
    s.inertia_kg_m2.row(i) *= std::sqrt(scale);
    s.inertia_kg_m2.col(i) *= std::sqrt(scale);
  }
  for (auto& t : s.thrusters) {
    t.thrust_n *= std::max(0.1, 1.0 + d.thrust_sigma * rng.Normal());
    t.direction_B = SmallRotation(rng, d.thruster_misalignment_sigma_rad) * t.direction_B;
  }
}

// The orbit's phase and start, from their own stream; both numbers are always drawn, so that
// turning one off leaves the other as it was.
void DisperseOrbit(environment::OrbitParams& orbit, const DispersionParams& d,
                   std::uint64_t case_seed) {
  Rng rng(MixSeed(case_seed, 2));
  const double true_anomaly_rad = rng.Uniform(0.0, kTwoPi);
  const double epoch_offset_s = rng.Uniform(0.0, d.epoch_window_s);
  if (d.orbit_phase) orbit.true_anomaly_rad = true_anomaly_rad;
  if (d.epoch_window_s > 0.0) orbit.epoch_offset_s = epoch_offset_s;
}

// The drawn fault's value for its class, from u uniform in [0, 1) (docs/faults.md).
double FaultValue(const fault::FaultClass& c, double u) {
  using fault::Component;
  using fault::Kind;
  if (c.component == Component::kGyro) {
    return c.kind == Kind::kBiasStep ? DegToRad(2.0 * u - 1.0)  // ±1 deg/s
           : c.kind == Kind::kNoisy  ? DegToRad(0.1 * u)        // σ up to 0.1 deg/s
                                     : 0.0;
  }
  if (c.kind == Kind::kScale) return c.component == Component::kCell ? 0.5 + u : u;
  if (c.kind == Kind::kNoisy) return 0.05 * u;  // σ up to 0.05 I_max
  if (c.kind == Kind::kStuck) return u;         // anywhere in [0, I_max)
  return 0.0;
}

// The case's fault, if it has one, from its own stream; every number is drawn whatever the
// outcome, in a fixed order.
void DisperseFault(sim::Scenario& s, const DispersionParams& d, std::uint64_t case_seed) {
  Rng rng(MixSeed(case_seed, 3));
  const double u_fault = rng.Uniform();
  const double u_class = rng.Uniform();
  const double u_index = rng.Uniform();
  const double u_start = rng.Uniform();
  const double u_value = rng.Uniform();
  if (!(u_fault < d.fault_probability)) return;
  const std::size_t n_classes = d.fault_kinds.size();
  const auto pick = std::min(n_classes - 1, static_cast<std::size_t>(u_class * static_cast<double>(n_classes)));
  const fault::FaultClass c = *fault::ParseClass(d.fault_kinds[pick]);
  const int lo = c.component == fault::Component::kGyro ? 0 : 1;
  const int hi = c.component == fault::Component::kCell       ? 4
                 : c.component == fault::Component::kThruster ? static_cast<int>(s.thrusters.size())
                                                               : 3;
  fault::Fault f;
  f.component = c.component;
  f.kind = c.kind;
  f.index = std::min(hi, lo + static_cast<int>(u_index * (hi - lo + 1)));
  const double start_s = d.fault_start_min_s + u_start * (d.fault_start_max_s - d.fault_start_min_s);
  f.start_s = std::clamp(std::round(start_s * 10.0) / 10.0, d.fault_start_min_s, d.fault_start_max_s);
  f.value = FaultValue(c, u_value);
  s.faults.push_back(f);
}

}  // namespace

sim::Scenario MakeCase(const sim::Scenario& base, const DispersionParams& d,
                       std::uint64_t campaign_seed, long case_index) {
  sim::Scenario s = base;
  const std::uint64_t seed = CaseSeed(campaign_seed, case_index);
  Rng rng(seed);
  // The draws always come in this order, so adding a dispersion never changes the attitude
  // and rate of a case.
  s.q_NB = rng.UniformRotation();
  for (int i = 0; i < 3; ++i) s.w_NB_B[i] = rng.Uniform(-d.rate_max_rad_s, d.rate_max_rad_s);
  s.seed = MixSeed(seed, 1);  // the run's own stream (noise during the run)
  if (d.enabled) DisperseHardware(s, base, d, rng);
  if (s.orbit.central_body != "none") DisperseOrbit(s.orbit, d, seed);
  if (d.fault_probability > 0.0) DisperseFault(s, d, seed);
  return s;
}

}  // namespace heliotrope::campaign

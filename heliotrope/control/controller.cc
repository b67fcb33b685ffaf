#include "heliotrope/control/controller.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/core/parameter_ranges.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/math/rotation.h"

namespace heliotrope::control {
namespace {
constexpr std::array<double, 6> kFullGains{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
}  // namespace

std::string_view ModeName(Mode mode) {
  switch (mode) {
    case Mode::kRateDamping:
      return "rate_damping";
    case Mode::kSearch:
      return "search";
    case Mode::kTurn:
      return "turn";
    case Mode::kHold:
      return "hold";
    case Mode::kWait:
      return "wait";
  }
  return "unknown";
}

void ValidateControllerParams(const ControllerParams& p, const sensor::SensorMount& mount) {
  sim::CheckRanges(sim::Group::kControl, &p);
  // The rules between members (the ranges are the table's); messages name members in SI.
  if (p.rate_damping_exit_rad_s > p.rate_damping_enter_rad_s) {
    throw ParameterError(
        "rate_damping_exit_rad_s", fmt::format("{}", p.rate_damping_exit_rad_s),
        fmt::format("at most rate_damping_enter_rad_s = {}", p.rate_damping_enter_rad_s));
  }
  if (p.hold_exit_rad < p.hold_enter_rad) {
    throw ParameterError("hold_exit_rad", fmt::format("{}", p.hold_exit_rad),
                         fmt::format("at least hold_enter_rad = {}", p.hold_enter_rad));
  }
  const auto axis = TryNormalize(p.search_axis_B);
  sensor::ValidateSensorMount(mount);
  const Eigen::Vector3d boresight_B = mount.R_BS.col(0);
  if (!axis || std::abs(axis->dot(boresight_B)) > 1e-9) {
    throw ParameterError(
        "search_axis_B",
        fmt::format("[{}, {}, {}]", p.search_axis_B.x(), p.search_axis_B.y(), p.search_axis_B.z()),
        fmt::format("a non-zero body axis perpendicular to the sensor boresight [{}, {}, {}]",
                    boresight_B.x(), boresight_B.y(), boresight_B.z()));
  }
}

CsoController::CsoController(const ControllerParams& params, const sensor::SensorMount& mount,
                             const dynamics::RigidBody& body, dynamics::ThrusterSet thrusters)
    : params_(params), R_BS_(mount.R_BS), thrusters_(std::move(thrusters)) {
  ValidateControllerParams(params_, mount);
  params_.e_target_B.normalize();
  search_B_ = params_.search_axis_B.normalized();
  search_alt_B_ = R_BS_.col(0).cross(search_B_).normalized();
  // The Sun enters the field of view within half a turn unless it lies near the axis: switch
  // after a little more than half a turn.
  search_turn_s_ = 0.55 * kTwoPi / params_.search_rate_rad_s;
  search_limit_s_ = params_.search_max_turns * kTwoPi / params_.search_rate_rad_s;
  // (1e-9: a confirmation time that is a whole number of periods is that number)
  confirm_cycles_ =
      std::max(1L, std::lround(std::ceil(params_.sun_confirm_s / params_.period_s - 1e-9)));
  const Eigen::Vector3d j = body.inertia().diagonal();
  kd_ = 2.0 * params_.damping * params_.bandwidth_rad_s * j;
  rate_gain_ = 2.0 * params_.bandwidth_rad_s / params_.damping;  // (4 J ω_n²) / (2 ζ J ω_n)
}

// The mode without a reading (or, in wait, without one that has found the Sun): search,
// until the bounded search is spent; then wait, until the retry period is over; then the
// bounded search again.
Mode CsoController::DarkMode(ControllerState* state) const {
  if (state->search_spent_s < search_limit_s_) return Mode::kSearch;
  if (state->wait_s < params_.search_retry_s) return Mode::kWait;
  state->search_spent_s = 0.0;
  state->wait_s = 0.0;
  state->search_s = 0.0;
  return Mode::kSearch;
}

ControlOutput CsoController::Step(const ControlInput& in, ControllerState* state) const {
  ControlOutput out;
  out.closed_thrusters = state->closed_thrusters;
  CsoError error;
  if (in.sun_valid) error = ComputeCsoError(R_BS_ * in.sun_S, params_.e_target_B);  // eq. (10)
  const double w_max = in.w_B.cwiseAbs().maxCoeff();

  state->sun_cycles = in.sun_valid ? state->sun_cycles + 1 : 0;
  if (state->sun_cycles >= confirm_cycles_) {  // the Sun is found: the dark is over
    state->search_spent_s = 0.0;
    state->wait_s = 0.0;
  }
  Mode& mode = state->mode;
  if (!in.sun_valid || (mode == Mode::kWait && state->sun_cycles < confirm_cycles_)) {
    mode = DarkMode(state);
  } else if (mode == Mode::kRateDamping ? w_max > params_.rate_damping_exit_rad_s
                                        : w_max > params_.rate_damping_enter_rad_s) {
    mode = Mode::kRateDamping;
  } else if (mode == Mode::kHold) {
    if (error.alpha_c > params_.hold_exit_rad) mode = Mode::kTurn;
  } else {
    mode = error.alpha_c < params_.hold_enter_rad ? Mode::kHold : Mode::kTurn;
  }
  if (mode != Mode::kSearch) state->search_s = 0.0;
  out.mode = mode;
  out.alpha_c_rad = in.sun_valid ? error.alpha_c : 0.0;

  Eigen::Vector3d w_cmd = Eigen::Vector3d::Zero();
  if (mode == Mode::kSearch) {
    const bool alternate = static_cast<long>(state->search_s / search_turn_s_) % 2 == 1;
    w_cmd = params_.search_rate_rad_s * (alternate ? search_alt_B_ : search_B_);
    state->search_s += params_.period_s;
    state->search_spent_s += params_.period_s;
  } else if (mode == Mode::kWait) {
    state->wait_s += params_.period_s;  // ω_c = 0: the rates damped to the dead band
  } else if (mode == Mode::kTurn || mode == Mode::kHold) {
    w_cmd = -rate_gain_ * error.sigma;
    const double norm = w_cmd.norm();
    if (norm > params_.rate_limit_rad_s) w_cmd *= params_.rate_limit_rad_s / norm;
  }

  const double on_level = params_.rate_deadband_rad_s;
  const double off_level = on_level * (1.0 - params_.hysteresis);
  for (int i = 0; i < 3; ++i) {
    const double e = w_cmd[i] - in.w_B[i];
    const int sign = e > 0.0 ? 1 : -1;
    int& firing = state->firing[static_cast<std::size_t>(i)];
    if (firing == sign && std::abs(e) > off_level) {
      // keep firing
    } else if (std::abs(e) > on_level) {
      firing = sign;
    } else {
      firing = 0;
    }
    double torque = firing != 0 ? thrusters_.group_torque(i, firing) : 0.0;
    if (firing != 0 && (state->closed_thrusters != 0 || state->group_gain != kFullGains))
        [[unlikely]] {
      torque = thrusters_.group_torque(i, firing, state->closed_thrusters) *
               state->group_gain[static_cast<std::size_t>(2 * i + (firing > 0 ? 0 : 1))];
      if (!(torque > 0.0)) firing = 0;  // no thruster left for this sense of the axis
    }
    out.sign[static_cast<std::size_t>(i)] = firing;
    if (firing == 0) continue;
    const double wanted = kd_[i] * std::abs(e) * params_.period_s / torque;
    out.on_time_s[static_cast<std::size_t>(i)] =
        std::clamp(wanted, thrusters_.group_min_on_time(i, firing), params_.period_s);
  }
  return out;
}

int CsoController::Pulses(const ControlOutput& output, std::span<dynamics::Pulse> pulses) const {
  if (pulses.size() < pulse_capacity()) {
    throw std::length_error(
        fmt::format("CsoController::Pulses: a buffer of {} pulses; the {} thrusters need {}",
                    pulses.size(), thrusters_.size(), pulse_capacity()));
  }
  std::size_t n = 0;
  for (int i = 0; i < 3; ++i) {
    const int sign = output.sign[static_cast<std::size_t>(i)];
    if (sign == 0) continue;
    for (int k : thrusters_.group(i, sign)) {
      if ((output.closed_thrusters >> k & 1U) != 0) continue;
      pulses[n++] = {k, 0.0, output.on_time_s[static_cast<std::size_t>(i)]};
    }
  }
  return static_cast<int>(n);
}

}  // namespace heliotrope::control

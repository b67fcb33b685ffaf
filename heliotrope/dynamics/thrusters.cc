#include "heliotrope/dynamics/thrusters.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::dynamics {

std::vector<Thruster> CouplesLayout(double thrust_n, double lever_arm_m, double min_on_time_s,
                                    double isp_s) {
  std::vector<Thruster> out;
  // For torque +s about axis a: two thrusters on the axis b = a+1 at ±arm, pushing along
  // ±c (c = a+2) so that r × F = s·arm·thrust·e_a for each.
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int s : {+1, -1}) {
      for (int side : {+1, -1}) {
        Eigen::Vector3d r = Eigen::Vector3d::Zero(), d = Eigen::Vector3d::Zero();
        r[b] = side * lever_arm_m;
        d[c] = side * s;  // e_b × e_c = e_a
        out.push_back({r, d, thrust_n, min_on_time_s, isp_s});
      }
    }
  }
  return out;
}

ThrusterSet::ThrusterSet(std::vector<Thruster> thrusters) : thrusters_(std::move(thrusters)) {
  const auto fail = [](int k, const std::string& what) {
    throw ParameterError("thrusters",
                         k < 0 ? std::string("the list") : fmt::format("thruster {}", k + 1), what);
  };
  if (thrusters_.empty() || static_cast<int>(thrusters_.size()) > kMaxThrusters) {
    fail(-1, fmt::format("1 to {} thrusters (got {}): a control cycle's pulses are held in a "
                         "fixed buffer of {}, one per thruster",
                         kMaxThrusters, thrusters_.size(), kMaxPulses));
  }
  for (int k = 0; k < size(); ++k) {
    Thruster& t = thrusters_[static_cast<std::size_t>(k)];
    if (!t.position_B.allFinite() || t.position_B.cwiseAbs().maxCoeff() > kMaxThrusterPositionM)
      fail(k, fmt::format("a finite position in m, each coordinate within +/- {:.0f}",
                          kMaxThrusterPositionM));
    const double n = t.direction_B.norm();
    if (!t.direction_B.allFinite() || !(n > 0.0)) fail(k, "a finite non-zero direction");
    t.direction_B /= n;
    if (!std::isfinite(t.thrust_n) || !(t.thrust_n > 0.0) || t.thrust_n > kMaxThrustN)
      fail(k, fmt::format("a finite thrust_n in N, 0 < thrust_n <= {:.0f}", kMaxThrustN));
    if (!std::isfinite(t.min_on_time_s) || t.min_on_time_s < 0.0)
      fail(k, "a finite min_on_time_s >= 0");
    if (!std::isfinite(t.isp_s) || !(t.isp_s > 0.0)) fail(k, "a finite isp_s > 0");
    torques_.push_back(t.position_B.cross(t.thrust_n * t.direction_B));
    mass_flows_.push_back(t.thrust_n / (t.isp_s * kStandardGravity));
  }
  const double cos_limit = std::cos(DegToRad(25.0));
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {+1, -1}) {
      const int g = GroupIndex(axis, sign);
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[axis] = sign;
      Eigen::Vector3d total = Eigen::Vector3d::Zero();
      for (int k = 0; k < size(); ++k) {
        const Eigen::Vector3d& tq = torques_[static_cast<std::size_t>(k)];
        if (tq.norm() > 0.0 && tq.dot(e) >= cos_limit * tq.norm()) {
          groups_[static_cast<std::size_t>(g)].push_back(k);
          total += tq;
          group_min_on_[static_cast<std::size_t>(g)] =
              std::max(group_min_on_[static_cast<std::size_t>(g)],
                       thrusters_[static_cast<std::size_t>(k)].min_on_time_s);
        }
      }
      if (groups_[static_cast<std::size_t>(g)].empty()) {
        fail(-1, fmt::format("a thruster whose torque points within 25 deg of {}{}",
                             sign > 0 ? "+" : "-", "XYZ"[axis]));
      }
      group_torque_[static_cast<std::size_t>(g)] = total.dot(e);
    }
  }
}

double ThrusterSet::group_torque(int axis, int sign, std::uint32_t closed) const {
  if (closed == 0) return group_torque(axis, sign);
  double total = 0.0;
  for (int k : group(axis, sign)) {
    if ((closed >> k & 1U) == 0) total += sign * torques_[static_cast<std::size_t>(k)][axis];
  }
  return total;
}

std::span<const int> ThrusterSet::group(int axis, int sign) const {
  return groups_[static_cast<std::size_t>(GroupIndex(axis, sign))];
}

BodyState PropagateCycle(const RigidBody& body, const ThrusterSet& thrusters,
                         const BodyState& state, std::span<const Pulse> pulses, double span_s,
                         double step_s, const Eigen::Vector3d& disturbance_B,
                         ThrusterTally* tally) {
  if (pulses.size() > static_cast<std::size_t>(kMaxPulses)) {
    throw std::length_error(fmt::format("PropagateCycle: {} pulses; a cycle holds at most {}",
                                        pulses.size(), kMaxPulses));
  }
  for (const Pulse& p : pulses) {
    const double on = p.end_s - p.start_s;
    if (on <= 0.0) continue;
    const double flow = thrusters.mass_flow(p.thruster);
    tally->fuel_kg += flow * on * p.gain;
    tally->pulses += 1;
    tally->impulse_n_s +=
        thrusters.thrusters()[static_cast<std::size_t>(p.thruster)].thrust_n * on * p.gain;
  }
  BodyState x = state;
  std::array<double, 2 * kMaxPulses + 1> edges{};
  // Step k spans [k·step, (k+1)·step], the last ending at span_s exactly (no sliver steps
  // from accumulated rounding).
  const long n_steps = std::max(1L, static_cast<long>(std::ceil(span_s / step_s - 1e-9)));
  for (long k = 0; k < n_steps; ++k) {
    const double t = static_cast<double>(k) * step_s;
    const double t_end = k + 1 == n_steps ? span_s : static_cast<double>(k + 1) * step_s;
    // The pulse edges strictly inside this step, in order.
    int n = 0;
    for (const Pulse& p : pulses) {
      for (double edge : {p.start_s, p.end_s}) {
        if (edge > t && edge < t_end) edges[static_cast<std::size_t>(n++)] = edge;
      }
    }
    std::sort(edges.begin(), edges.begin() + n);
    edges[static_cast<std::size_t>(n++)] = t_end;
    double a = t;
    for (int i = 0; i < n; ++i) {
      const double b = edges[static_cast<std::size_t>(i)];
      if (b <= a) continue;
      const double mid = 0.5 * (a + b);
      Eigen::Vector3d torque = disturbance_B;
      for (const Pulse& p : pulses) {
        if (p.start_s <= mid && mid < p.end_s) torque += thrusters.torque(p.thruster) * p.gain;
      }
      x = Rk4Step(body, x, torque, b - a);
      a = b;
    }
  }
  return x;
}

}  // namespace heliotrope::dynamics

#include "heliotrope/fault/fault.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::fault {
namespace {

constexpr std::array<Kind, 5> kCellKinds{Kind::kDead, Kind::kStuck, Kind::kStuckMax, Kind::kScale,
                                         Kind::kNoisy};
constexpr std::array<Kind, 3> kThrusterKinds{Kind::kStuckOff, Kind::kStuckOn, Kind::kScale};
constexpr std::array<Kind, 3> kGyroKinds{Kind::kStuck, Kind::kBiasStep, Kind::kNoisy};
constexpr std::array<Component, 3> kComponents{Component::kCell, Component::kThruster,
                                               Component::kGyro};

// The kind's allowed values [lo, hi] in SI and how the message says them.
struct ValueRange {
  double lo, hi;
  std::string_view allowed;
};
ValueRange RangeOf(Component c, Kind k) {
  if (!TakesValue(c, k)) return {0.0, 0.0, "0 (the kind takes no value)"};
  if (c == Component::kGyro) {
    return k == Kind::kBiasStep ? ValueRange{-kTwoPi, kTwoPi, "-2 pi <= value <= 2 pi rad/s"}
                                : ValueRange{0.0, kTwoPi, "0 <= value <= 2 pi rad/s"};
  }
  if (k == Kind::kScale) return {0.0, 10.0, "a gain 0 <= value <= 10"};
  return {0.0, 1.0, "0 <= value <= 1 (x I_max)"};
}

template <typename F>
void ForActive(std::span<const Fault> faults, double t_s, Component component, F&& f) {
  for (const Fault& fault : faults) {
    if (fault.component == component && fault.ActiveAt(t_s)) f(fault);
  }
}

}  // namespace

std::string_view ComponentName(Component component) {
  switch (component) {
    case Component::kCell:
      return "cell";
    case Component::kThruster:
      return "thruster";
    case Component::kGyro:
      return "gyro";
  }
  return "?";
}

std::string_view KindName(Kind kind) {
  switch (kind) {
    case Kind::kDead:
      return "dead";
    case Kind::kStuck:
      return "stuck";
    case Kind::kStuckMax:
      return "stuck_max";
    case Kind::kScale:
      return "scale";
    case Kind::kNoisy:
      return "noisy";
    case Kind::kStuckOff:
      return "stuck_off";
    case Kind::kStuckOn:
      return "stuck_on";
    case Kind::kBiasStep:
      return "bias_step";
  }
  return "?";
}

std::optional<Component> ParseComponent(std::string_view name) {
  for (Component c : kComponents) {
    if (ComponentName(c) == name) return c;
  }
  return std::nullopt;
}

std::span<const Kind> KindsOf(Component component) {
  switch (component) {
    case Component::kCell:
      return kCellKinds;
    case Component::kThruster:
      return kThrusterKinds;
    case Component::kGyro:
      return kGyroKinds;
  }
  return {};
}

std::optional<Kind> ParseKind(Component component, std::string_view name) {
  for (Kind k : KindsOf(component)) {
    if (KindName(k) == name) return k;
  }
  return std::nullopt;
}

bool TakesValue(Component c, Kind k) {
  switch (k) {
    case Kind::kScale:
    case Kind::kNoisy:
    case Kind::kBiasStep:
      return true;
    case Kind::kStuck:
      return c == Component::kCell;
    default:
      return false;
  }
}

std::string ClassName(const FaultClass& fault_class) {
  return fmt::format("{}:{}", ComponentName(fault_class.component), KindName(fault_class.kind));
}

std::optional<FaultClass> ParseClass(std::string_view name) {
  const std::size_t colon = name.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  const auto component = ParseComponent(name.substr(0, colon));
  if (!component) return std::nullopt;
  const auto kind = ParseKind(*component, name.substr(colon + 1));
  if (!kind) return std::nullopt;
  return FaultClass{*component, *kind};
}

std::vector<FaultClass> AllClasses() {
  std::vector<FaultClass> classes;
  for (Component c : kComponents) {
    for (Kind k : KindsOf(c)) classes.push_back({c, k});
  }
  return classes;
}

void ValidateFault(const Fault& f, int n_thrusters, double max_time_s) {
  const int lo = f.component == Component::kGyro ? 0 : 1;
  const int hi = f.component == Component::kCell       ? 4
                 : f.component == Component::kThruster ? n_thrusters
                                                       : 3;
  if (f.index < lo || f.index > hi) {
    throw ParameterError("index", fmt::format("{}", f.index),
                         f.component == Component::kGyro
                             ? std::string("a gyro axis 1..3, or 0 for all three")
                             : fmt::format("a {} {}..{}", ComponentName(f.component), lo, hi));
  }
  if (!ParseKind(f.component, KindName(f.kind))) {
    throw ParameterError("kind", std::string(KindName(f.kind)),
                         fmt::format("a kind a {} can have", ComponentName(f.component)));
  }
  if (!(f.start_s >= 0.0 && f.start_s <= max_time_s)) {
    throw ParameterError("start_s", fmt::format("{}", f.start_s),
                         fmt::format("0 <= start_s <= {}", max_time_s));
  }
  if (!(f.duration_s > 0.0) || (std::isfinite(f.duration_s) && f.duration_s > max_time_s) ||
      std::isnan(f.duration_s)) {
    throw ParameterError("duration_s", fmt::format("{}", f.duration_s),
                         fmt::format("0 < duration_s <= {} (unset: to the end)", max_time_s));
  }
  const ValueRange range = RangeOf(f.component, f.kind);
  if (!(f.value >= range.lo && f.value <= range.hi)) {
    throw ParameterError("value", fmt::format("{}", f.value),
                         fmt::format("for a {} {} fault, {}", ComponentName(f.component),
                                     KindName(f.kind), range.allowed));
  }
}

std::string Label(const Fault& f) {
  std::string label =
      fmt::format("{}{}:{}@{}", ComponentName(f.component), f.index, KindName(f.kind), f.start_s);
  if (std::isfinite(f.duration_s)) label += fmt::format("+{}", f.duration_s);
  return label;
}

std::string Labels(std::span<const Fault> faults) {
  if (faults.empty()) return "none";
  std::string out;
  for (const Fault& f : faults) out += (out.empty() ? "" : ";") + Label(f);
  return out;
}

namespace {

bool ParseDouble(std::string_view text, double* value) {
  if (text.empty()) return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(*value);
}

}  // namespace

std::optional<Fault> ParseLabel(std::string_view label) {
  const std::size_t colon = label.find(':');
  const std::size_t at = label.find('@');
  if (colon == std::string_view::npos || at == std::string_view::npos || at < colon) {
    return std::nullopt;
  }
  std::size_t digits = colon;
  while (digits > 0 && label[digits - 1] >= '0' && label[digits - 1] <= '9') --digits;
  Fault f;
  const auto component = ParseComponent(label.substr(0, digits));
  const std::string_view index = label.substr(digits, colon - digits);
  if (!component || index.empty() || index.size() > 2) return std::nullopt;
  f.component = *component;
  std::from_chars(index.data(), index.data() + index.size(), f.index);
  const auto kind = ParseKind(f.component, label.substr(colon + 1, at - colon - 1));
  if (!kind) return std::nullopt;
  f.kind = *kind;
  std::string_view times = label.substr(at + 1);
  const std::size_t plus = times.find('+');
  if (plus != std::string_view::npos) {
    if (!ParseDouble(times.substr(plus + 1), &f.duration_s) || !(f.duration_s > 0.0)) {
      return std::nullopt;
    }
    times = times.substr(0, plus);
  }
  if (!ParseDouble(times, &f.start_s) || f.start_s < 0.0) return std::nullopt;
  return f;
}

std::optional<std::vector<Fault>> ParseLabels(std::string_view labels) {
  std::vector<Fault> faults;
  if (labels == "none") return faults;
  while (true) {
    const std::size_t end = labels.find(';');
    const auto f = ParseLabel(labels.substr(0, end));
    if (!f) return std::nullopt;
    faults.push_back(*f);
    if (end == std::string_view::npos) return faults;
    labels.remove_prefix(end + 1);
  }
}

void ApplyCellFaultsAtCell(std::span<const Fault> faults, double t_s, double i_max,
                           const std::array<double, 4>& z, sensor::Currents* currents) {
  ForActive(faults, t_s, Component::kCell, [&](const Fault& f) {
    const auto n = static_cast<std::size_t>(f.index - 1);
    double& i = (*currents)[n];
    if (f.kind == Kind::kScale) i = std::clamp(i * f.value, 0.0, i_max);
    if (f.kind == Kind::kNoisy) i = std::clamp(i + f.value * i_max * z[n], 0.0, i_max);
  });
}

void ApplyCellFaultsAtOutput(std::span<const Fault> faults, double t_s, double i_max,
                             sensor::Currents* currents) {
  ForActive(faults, t_s, Component::kCell, [&](const Fault& f) {
    double& i = (*currents)[static_cast<std::size_t>(f.index - 1)];
    if (f.kind == Kind::kDead) i = 0.0;
    if (f.kind == Kind::kStuck) i = f.value * i_max;
    if (f.kind == Kind::kStuckMax) i = i_max;
  });
}

bool NoisyCellActive(std::span<const Fault> faults, double t_s) {
  bool noisy = false;
  ForActive(faults, t_s, Component::kCell,
            [&](const Fault& f) { noisy = noisy || f.kind == Kind::kNoisy; });
  return noisy;
}

Eigen::Vector3d ApplyGyroFaults(std::span<const Fault> faults, double t_s,
                                const Eigen::Vector3d& w_held, const Eigen::Vector3d& w_new,
                                const Eigen::Vector3d& z) {
  Eigen::Vector3d w = w_new;
  // Stuck first: a frozen axis gives its held output whatever else acts on it.
  std::array<bool, 3> stuck{};
  ForActive(faults, t_s, Component::kGyro, [&](const Fault& f) {
    for (int axis = 0; axis < 3; ++axis) {
      if (f.index != 0 && f.index != axis + 1) continue;
      if (f.kind == Kind::kStuck) stuck[static_cast<std::size_t>(axis)] = true;
      if (f.kind == Kind::kBiasStep) w[axis] += f.value;
      if (f.kind == Kind::kNoisy) w[axis] += f.value * z[axis];
    }
  });
  for (int axis = 0; axis < 3; ++axis) {
    if (stuck[static_cast<std::size_t>(axis)]) w[axis] = w_held[axis];
  }
  return w;
}

bool NoisyGyroActive(std::span<const Fault> faults, double t_s) {
  bool noisy = false;
  ForActive(faults, t_s, Component::kGyro,
            [&](const Fault& f) { noisy = noisy || f.kind == Kind::kNoisy; });
  return noisy;
}

void ApplyThrusterFaults(std::span<const Fault> faults, double t_s, double period_s,
                         std::span<dynamics::Pulse, dynamics::kMaxPulses> pulses, int* n_pulses) {
  ForActive(faults, t_s, Component::kThruster, [&](const Fault& f) {
    const int k = f.index - 1;
    const auto begin = pulses.begin();
    const auto end = begin + *n_pulses;
    const auto it = std::find_if(begin, end, [&](const dynamics::Pulse& p) { return p.thruster == k; });
    if (f.kind == Kind::kStuckOff) {
      if (it != end) {
        std::move(it + 1, end, it);
        --*n_pulses;
      }
    } else if (f.kind == Kind::kStuckOn) {
      const double gain = it != end ? it->gain : 1.0;
      const dynamics::Pulse on{.thruster = k, .start_s = 0.0, .end_s = period_s, .gain = gain};
      if (it != end) {
        *it = on;
      } else {
        pulses[static_cast<std::size_t>((*n_pulses)++)] = on;
      }
    } else if (f.kind == Kind::kScale && it != end) {
      it->gain *= f.value;
    }
  });
}

FaultSummary Summarize(std::span<const Fault> faults) {
  FaultSummary s;
  for (const Fault& f : faults) {
    s.cells = s.cells || f.component == Component::kCell;
    s.cells_noisy = s.cells_noisy || (f.component == Component::kCell && f.kind == Kind::kNoisy);
    s.gyro = s.gyro || f.component == Component::kGyro;
    s.gyro_noisy = s.gyro_noisy || (f.component == Component::kGyro && f.kind == Kind::kNoisy);
    s.thrusters = s.thrusters || f.component == Component::kThruster;
  }
  return s;
}

}  // namespace heliotrope::fault

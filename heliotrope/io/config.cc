#include "heliotrope/io/config.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cstdint>
#include <memory>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/dynamics/rigid_body.h"
#include "heliotrope/dynamics/thrusters.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/io/config_builder.h"
#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/toml_screen.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sim/parameters.h"

namespace heliotrope::io {
namespace {

using sim::Kind;
using sim::Parameter;

// `allowed` from the library, in the user's terms: each "member = SI value" of the rows of
// `group` becomes "key = the value as configured".
std::string InFileTerms(const Builder& b, std::string allowed, sim::Group group,
                        sim::Settings& s) {
  for (const Parameter& p : sim::Parameters()) {
    if (p.group != group || p.kind != Kind::kNumber) continue;
    const double si = *static_cast<const double*>(p.member(sim::GroupObject(s, group)));
    const std::string member = fmt::format("{} = {}", p.field, si);
    const std::size_t at = allowed.find(member);
    if (at == std::string::npos) continue;
    allowed.replace(at, member.size(), fmt::format("{} = {}", p.key, b.Echoed(std::string(p.key))));
  }
  return allowed;
}

// Runs `fn`, a library validator of the members below `prefix` in Settings; a ParameterError
// it throws becomes a ConfigError naming the member's key (through the parameter table), its
// value as configured and where it came from.
template <typename Fn>
void WithOrigin(const Builder& b, sim::Settings& s, std::string_view prefix, Fn&& fn) {
  try {
    fn();
  } catch (const ParameterError& error) {
    const std::string path = std::string(prefix) + error.field();
    const Parameter* p = sim::FindPath(path);
    const std::string key = p != nullptr ? std::string(p->key) : path;
    const std::string allowed =
        p != nullptr ? InFileTerms(b, error.allowed(), p->group, s) : error.allowed();
    throw ConfigError(fmt::format("{}: {} = {} is not allowed: {}", b.Origin(key), key,
                                  b.Has(key) ? b.Echoed(key) : Shorten(error.value()), allowed));
  }
}

// A vector read and checked as the row says: each component in range, or a direction.
Eigen::Vector3d ReadVector(const Parameter& p, const Builder& b) {
  const std::string key(p.key);
  if (p.kind == Kind::kDirection) {
    const Eigen::Vector3d v = b.Direction(key);
    if (!TryNormalize(v)) b.Fail(key, sim::AllowedInFile(p));
    return v;
  }
  const Eigen::Vector3d v = b.Vector3(key);
  for (double c : v) {
    if (!sim::InRange(p, c)) b.Fail(key, sim::AllowedInFile(p));
  }
  return v * p.unit.to_si;
}

// The key of row `p` into its member of `s`, in SI, its range checked in file units.
void ReadParameter(const Parameter& p, const Builder& b, sim::Settings* s) {
  if (p.member == nullptr) return;  // read with what it decides (ReadDerived)
  void* m = p.member(sim::GroupObject(*s, p.group));
  const std::string key(p.key);
  const auto integer = [&] {
    return b.IntegerIn(key, p.range.int_min, p.range.int_max, sim::AllowedInFile(p));
  };
  switch (p.kind) {
    case Kind::kNumber:
      *static_cast<double*>(m) =
          b.NumberIn(key, p.range.min, p.range.max, p.range.min_open, p.range.max_open,
                     sim::AllowedInFile(p)) *
          p.unit.to_si;
      break;
    case Kind::kInt:  // checked as 64-bit integers: a cast to int would wrap 2^32 + 10 to 10
      *static_cast<int*>(m) = static_cast<int>(integer());
      break;
    case Kind::kLong:
      *static_cast<long*>(m) = static_cast<long>(integer());
      break;
    case Kind::kUint64:
      *static_cast<std::uint64_t*>(m) = static_cast<std::uint64_t>(integer());
      break;
    case Kind::kBool:
      *static_cast<bool*>(m) = b.Bool(key);
      break;
    case Kind::kString:
      *static_cast<std::string*>(m) = b.String(key);
      break;
    case Kind::kStrings:
      *static_cast<std::vector<std::string>*>(m) = b.Strings(key);
      break;
    case Kind::kVector3:
    case Kind::kDirection:
      *static_cast<Eigen::Vector3d*>(m) = ReadVector(p, b);
      break;
    case Kind::kMatrix3:
      *static_cast<Eigen::Matrix3d*>(m) = b.Matrix3(key);
      if (!static_cast<Eigen::Matrix3d*>(m)->allFinite()) b.Fail(key, sim::AllowedInFile(p));
      break;
    default:
      break;
  }
}

// thrusters.custom, or the couples.
void ReadThrusters(const Builder& b, sim::Scenario* s, const sim::CouplesParams& couples) {
  const auto custom = b.Rows("thrusters.custom", 9);
  if (custom.empty()) {
    s->thrusters = sim::CouplesThrusters(couples);
    return;
  }
  s->thrusters.clear();
  for (const auto& r : custom) {
    s->thrusters.push_back({{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, r[6], r[7], r[8]});
  }
  try {
    dynamics::ThrusterSet check(s->thrusters);
  } catch (const ParameterError& error) {
    b.Fail("thrusters.custom", error.value() + ": " + error.allowed());
  }
}

// The Sun in N at t = 0: with an orbit, its environment's (the ephemeris' Sun seen from the
// spacecraft); else the fixed spacecraft.sun_n.
Eigen::Vector3d InitialSun(const Builder& b, sim::Settings* settings) {
  const sim::Scenario& s = settings->scenario;
  std::shared_ptr<const environment::Environment> world;
  WithOrigin(b, *settings, "",
             [&] { world = environment::MakeEnvironment(s.orbit, s.time_limit_s); });
  return world ? world->At(0.0).sun_N : s.sun_N;
}

// initial.attitude, or the attitude at which the Sun is seen at the initial angles.
void ReadAttitude(const Builder& b, sim::Settings* settings) {
  sim::Scenario& s = settings->scenario;
  const auto attitude = b.Numbers("initial.attitude");
  if (attitude.empty()) {
    s.q_NB = sim::AttitudeFromSunAngles(settings->initial_sun.alpha_rad,
                                        settings->initial_sun.phi_rad, s.sensor_mount.R_BS,
                                        InitialSun(b, settings));
    return;
  }
  Eigen::Vector4d q = Eigen::Vector4d::Zero();  // Eigen's coefficient order (x, y, z, w)
  if (attitude.size() == 4) q = {attitude[1], attitude[2], attitude[3], attitude[0]};
  const double largest = q.cwiseAbs().maxCoeff();
  if (attitude.size() != 4 || !q.allFinite() || !(largest > 0.0)) {
    b.Fail("initial.attitude", "[] or four finite numbers w, x, y, z, not all zero");
  }
  s.q_NB.coeffs() = (q / largest).normalized();
}

// Every key into `s`, each range checked as it is read; then the rules between keys, by the
// library's validators, reported by key.
void ReadSettings(const Builder& b, sim::Settings* s) {
  for (const Parameter& p : sim::Parameters()) ReadParameter(p, b, s);
  sim::Scenario& scenario = s->scenario;
  WithOrigin(b, *s, "sensor.", [&] { sensor::ValidatePyramidSensorParams(scenario.sensor); });
  WithOrigin(b, *s, "sensor_mount.", [&] { sensor::ValidateSensorMount(scenario.sensor_mount); });
  WithOrigin(b, *s, "control.", [&] {
    control::ValidateControllerParams(scenario.control, scenario.sensor_mount);
  });
  WithOrigin(b, *s, "", [&] { dynamics::RigidBody check(scenario.inertia_kg_m2); });
  ReadThrusters(b, &scenario, s->couples);
  ReadFaults(b, &scenario);
  WithOrigin(b, *s, "gyro.", [&] { dynamics::ValidateGyroParams(scenario.gyro); });
  WithOrigin(b, *s, "dispersion.", [&] { campaign::ValidateDispersion(s->dispersion); });
  ReadAttitude(b, s);
  // Also the estimator's name, reported under estimator.name (its member, estimator_name).
  WithOrigin(b, *s, "", [&] { sim::ValidateScenario(scenario); });
}

// The merged document of `text` (none: the default alone), then `sets`.
void Merge(Builder& builder, const std::optional<std::string_view>& text, std::string_view source,
           const std::vector<std::string>& sets) {
  if (text) {
    const std::string name = Shorten(source, 4 * kEchoBytes);
    if (text->size() > kMaxConfigBytes) {
      throw ConfigError(fmt::format("{}: {}", name, TooBig("the document", text->size())));
    }
    CheckText(*text, [&](int line) { return fmt::format("{}:{}", name, line); });
    toml::table table;
    try {
      table = toml::parse(*text, name);
    } catch (const toml::parse_error& error) {
      throw ConfigError(fmt::format("{}:{}: not valid TOML: {}", name, error.source().begin.line,
                                    Shorten(error.description(), 4 * kEchoBytes)));
    }
    builder.Apply(table, name);
  }
  for (const std::string& setting : sets) ApplySet(builder, setting);
}

Config Build(const std::optional<std::string_view>& text, std::string_view source,
             const std::vector<std::string>& sets) {
  Builder builder;
  Merge(builder, text, source, sets);
  sim::Settings settings;
  ReadSettings(builder, &settings);
  Config config;
  config.sensor = settings.scenario.sensor;
  config.estimator_name = settings.scenario.estimator_name;
  config.scenario = settings.scenario;
  config.dispersion = settings.dispersion;
  config.cases = settings.campaign.cases;
  config.campaign_seed = settings.campaign.seed;
  config.resolved = builder.Resolved();
  const double min_eps_pr = sensor::MinEpsPrWithoutSingleFace(config.sensor.beta);
  if (config.sensor.eps_pr < min_eps_pr) {
    config.warnings.push_back(fmt::format(
        "sensor.eps_pr_deg = {} is below arccos(cos alpha_gr * cos beta) = {:.4f} deg: a single "
        "lit face, and so recovery errors, appear below alpha_gr = {:.4f} deg",
        RadToDeg(config.sensor.eps_pr), RadToDeg(min_eps_pr),
        RadToDeg(sensor::AlphaGr(config.sensor.beta))));
  }
  return config;
}

// The text of the --config file `path`: a regular file (never a device such as /dev/zero, a
// FIFO or a socket, which need not end) of at most kMaxConfigBytes.
std::string ReadConfigFile(const std::string& path) {
  try {
    return ReadRegularFile(path, kMaxConfigBytes);
  } catch (const FileError& error) {
    const std::string shown = Shorten(path, 4 * kEchoBytes);
    if (error.too_big_bytes() > 0) {
      throw ConfigError(
          fmt::format("--config {}: {}", shown, TooBig("the file", error.too_big_bytes())));
    }
    throw ConfigError(fmt::format("--config {}: cannot read the file: {}; a regular TOML file is "
                                  "needed",
                                  shown, error.reason()));
  }
}

}  // namespace

std::string_view DefaultConfigToml() {
  static const std::string document = sim::DefaultDocument();
  return document;
}

ConfigError::ConfigError(const std::string& message) : std::runtime_error(OneLine(message)) {}

Config LoadConfig(const std::optional<std::string>& path, const std::vector<std::string>& sets) {
  if (!path) return Build(std::nullopt, "", sets);
  return Build(ReadConfigFile(*path), *path, sets);
}

Config ParseConfig(const std::optional<std::string_view>& text, std::string_view source,
                   const std::vector<std::string>& sets) {
  return Build(text, source, sets);
}

}  // namespace heliotrope::io

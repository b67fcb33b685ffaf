// `heliotrope albedo`: for one geometry, the four cells' currents from the sunlight the Moon or
// the Earth reflects, beside the Sun's own (docs/albedo.md).

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/heliotrope/common.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/environment/albedo.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/study_csv.h"
#include "heliotrope/io/json.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/study/albedo_orbit.h"

namespace heliotrope::cli {
namespace {

namespace env = environment;

struct AlbedoOptions {
  ConfigOptions config;
  std::string body;
  double altitude_km = 0.0;
  std::string nadir;
  std::string sun;
  bool json = false;
};

void Run(const AlbedoOptions& options) {
  const io::Config config = Load(options.config);
  const sensor::PyramidSensor sensor(config.scenario.sensor);
  const env::Body body = options.body == "moon" ? env::Body::kMoon : env::Body::kEarth;
  const double radius_km = body == env::Body::kMoon ? env::kMoonRadiusKm : env::kEarthRadiusKm;
  if (!std::isfinite(options.altitude_km) || !(options.altitude_km > 0.0)) {
    throw UsageError(fmt::format(
        "--altitude-km {} is not allowed: the height above the body's mean radius in km, a "
        "finite number above 0",
        options.altitude_km));
  }
  const env::AlbedoView view =
      env::MakeAlbedoView(DirectionOption("--nadir-s", options.nadir),
                          DirectionOption("--sun-s", options.sun),
                          radius_km, radius_km + options.altitude_km);
  const double rho = env::AlbedoOf(config.scenario.albedo, body);
  const sensor::Currents albedo = env::ReflectedCurrents(sensor, view, rho);
  const sensor::Currents direct = sensor::MeasureCurrents(sensor, view.sun_S);
  const double fraction = env::LitVisibleFraction(view);
  if (options.json) {
    const io::Json json = {{"body", options.body},
                           {"altitude_km", options.altitude_km},
                           {"albedo", rho},
                           {"albedo_currents", albedo},
                           {"direct_currents", direct},
                           {"lit_visible_fraction", fraction}};
    fmt::print("{}\n", io::WriteJson(json));
    return;
  }
  fmt::print("{} (albedo {}) {} km below; its disc {} deg in radius, {}% of it lit\n",
             options.body, rho, options.altitude_km,
             RadToDeg(std::asin(view.sin_angular_radius)), 100.0 * fraction);
  fmt::print("currents in units of I_max, the Sun at 1 AU:\n");
  fmt::print("cell  albedo                  direct\n");
  for (int n = 0; n < 4; ++n) fmt::print("i{}    {:<23} {}\n", n + 1, albedo[n], direct[n]);
}

struct AlbedoOrbitOptions {
  ConfigOptions config;
  double step_s = study::kAlbedoOrbitDefaultStepS;
  int threads = DefaultThreads();
  std::optional<std::string> out;
};

void RunAlbedoOrbit(const AlbedoOrbitOptions& options) {
  const io::Config config = Load(options.config);
  const study::AlbedoOrbitStudy s =
      study::StudyAlbedoOverOrbit(config.scenario, options.step_s, options.threads);
  const std::string csv = io::AlbedoOrbitCsv(s);
  double hold_max = 0.0, worst = 0.0;
  std::vector<double> max_err(s.estimators.size(), 0.0), max_err_thr(s.estimators.size(), 0.0);
  std::vector<long> fake(s.estimators.size(), 0), fake_thr(s.estimators.size(), 0);
  long shadow = 0;
  for (const study::AlbedoOrbitPoint& p : s.points) {
    hold_max = std::max(hold_max, p.hold_max), worst = std::max(worst, p.worst);
    shadow += p.sun_fraction == 0.0 ? 1 : 0;
    for (std::size_t e = 0; e < s.estimators.size(); ++e) {
      if (p.sun_fraction == 0.0) {
        fake[e] += p.error_rad[e] >= 0.0 ? 1 : 0;
        fake_thr[e] += p.error_threshold_rad[e] >= 0.0 ? 1 : 0;
      } else {
        max_err[e] = std::max(max_err[e], p.error_rad[e]);
        max_err_thr[e] = std::max(max_err_thr[e], p.error_threshold_rad[e]);
      }
    }
  }
  if (options.out) {
    WriteFileAtomically(*options.out, csv);
  } else {
    fmt::print("{}", csv);
    return;
  }
  fmt::print(
      "one orbit, {:.1f} s, every {} s: R/a = {:.4f}, albedo {}; the central body's reflected "
      "light, the Sun at 1 AU\n",
      s.period_s, options.step_s, s.sin_angular_radius, s.albedo);
  fmt::print("largest on a face: {:.4f} I_max in hold (any roll), {:.4f} I_max in any attitude\n",
             hold_max, worst);
  fmt::print("in hold, the Sun-direction error in sunlight (largest) and estimates in full "
             "shadow ({} steps), without / with the dark threshold {} I_max:\n",
             shadow, s.threshold);
  for (std::size_t e = 0; e < s.estimators.size(); ++e) {
    fmt::print("  {:<6} {:.3f} / {:.3f} deg; {} / {} in shadow\n", s.estimators[e],
               RadToDeg(max_err[e]), RadToDeg(max_err_thr[e]), fake[e], fake_thr[e]);
  }
  fmt::print("wrote {}\n", ShownPath(*options.out));
}

}  // namespace

void AddAlbedoOrbitCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "albedo-orbit",
      "The central body's reflected light over one orbit: each face in hold and the largest in "
      "any attitude, and each estimator's Sun-direction error in hold without and with the "
      "dark threshold (docs/albedo.md)");
  auto options = std::make_shared<AlbedoOrbitOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--step-s", options->step_s,
                      fmt::format("[s] between the orbit's points (default {})",
                                  study::kAlbedoOrbitDefaultStepS));
  AddThreadsOption(*command, options->threads);
  command->add_option("--out", options->out, "CSV file to write (default: stdout)");
  command->callback([options] {
    if (options->out) CheckOutputFile(*options->out);
    RunAlbedoOrbit(*options);
  });
}

void AddAlbedoCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "albedo",
      "The four cells' currents from the Moon's or the Earth's reflected sunlight, and the "
      "Sun's own, for one geometry (docs/albedo.md)");
  auto options = std::make_shared<AlbedoOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--body", options->body, "moon or earth (albedo.moon, albedo.earth)")
      ->required()
      ->check(CLI::IsMember({"moon", "earth"}));
  command->add_option("--altitude-km", options->altitude_km,
                      "[km] height above the body's mean radius, > 0")
      ->required();
  command->add_option("--nadir-s", options->nadir,
                      "X,Y,Z: the direction to the body's centre in the sensor frame (any length "
                      "but zero)")
      ->required();
  command->add_option("--sun-s", options->sun,
                      "X,Y,Z: the Sun's direction in the sensor frame (the Sun at infinity)")
      ->required();
  command->add_flag("--json", options->json, "Print one JSON object");
  command->callback([options] { Run(*options); });
}

}  // namespace heliotrope::cli

// `heliotrope albedo`: for one geometry, the four cells' currents from the sunlight the Moon or
// the Earth reflects, beside the Sun's own (docs/albedo.md).

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "apps/heliotrope/common.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/environment/albedo.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/json.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"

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

}  // namespace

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

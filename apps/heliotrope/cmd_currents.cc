// `heliotrope currents`: the four photocell currents for a Sun direction (docs/specification.md
// §2).

#include <fmt/format.h>

#include <cmath>

#include "apps/heliotrope/common.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/json.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::cli {
namespace {

struct CurrentsOptions {
  ConfigOptions config;
  std::optional<double> alpha_deg;
  double phi_deg = 0.0;
  std::optional<std::string> sun;
  bool json = false;
};

void Run(const CurrentsOptions& options) {
  const io::Config config = Load(options.config);
  const sensor::PyramidSensor sensor(config.sensor);
  double alpha_deg = 0.0, phi_deg = 0.0;
  sensor::Currents currents{};
  double k = 0.0;
  if (options.sun) {
    const Eigen::Vector3d sun_S = DirectionOption("--sun", *options.sun);
    alpha_deg = RadToDeg(OffBoresightAngle(sun_S));
    phi_deg = RadToDeg(Azimuth(sun_S));
    currents = sensor::MeasureCurrents(sensor, sun_S);
    k = sensor.IlluminationFromCosAlpha(sun_S.x());
  } else {
    alpha_deg = *options.alpha_deg;
    phi_deg = options.phi_deg;
    if (!std::isfinite(alpha_deg) || alpha_deg < 0.0 || alpha_deg > 180.0) {
      throw UsageError(fmt::format(
          "--alpha {} is not allowed: an angle in degrees, 0 <= alpha <= 180", alpha_deg));
    }
    if (!std::isfinite(phi_deg)) {
      throw UsageError(fmt::format("--phi {} is not allowed: a finite angle in degrees", phi_deg));
    }
    const double alpha = DegToRad(alpha_deg);
    currents = sensor::MeasureCurrentsAt(sensor, alpha, DegToRad(phi_deg));
    k = alpha >= kHalfPi ? 0.0 : sensor.IlluminationFromCosAlpha(std::cos(alpha));
  }
  if (options.json) {
    const io::Json json = {
        {"currents", currents}, {"alpha_deg", alpha_deg}, {"phi_deg", phi_deg}, {"k", k}};
    fmt::print("{}\n", io::WriteJson(json));
    return;
  }
  fmt::print("sun at alpha = {} deg, phi = {} deg; illumination K = {}\n", alpha_deg, phi_deg, k);
  fmt::print("i1 = {}\ni2 = {}\ni3 = {}\ni4 = {}\n", currents[0], currents[1], currents[2],
             currents[3]);
}

}  // namespace

void AddCurrentsCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "currents",
      "The four photocell currents for a Sun direction (docs/specification.md section 2)");
  auto options = std::make_shared<CurrentsOptions>();
  AddConfigOptions(*command, options->config);
  auto* alpha = command->add_option("--alpha", options->alpha_deg,
                                    "[deg] off-boresight angle of the Sun, 0..180");
  auto* phi = command->add_option("--phi", options->phi_deg,
                                  "[deg] azimuth of the Sun from +Y towards +Z (default 0)");
  auto* sun = command->add_option("--sun", options->sun,
                                  "Sun vector X,Y,Z in the sensor frame (any length but zero)");
  alpha->excludes(sun);
  phi->excludes(sun);
  phi->needs(alpha);
  command->add_flag("--json", options->json, "Print one JSON object");
  command->callback([options] {
    if (!options->alpha_deg && !options->sun) {
      throw UsageError("currents needs the Sun: --alpha DEG [--phi DEG] or --sun X,Y,Z");
    }
    Run(*options);
  });
}

}  // namespace heliotrope::cli

// `heliotrope ephemeris`: the Sun and the Moon from the Earth at one UTC instant, by ERFA
// (docs/environment.md, "Ephemeris"): geocentric vectors with ICRF axes.

#include <fmt/format.h>

#include <array>
#include <string>

#include "apps/heliotrope/common.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/environment/ephemeris.h"
#include "heliotrope/environment/time_scales.h"
#include "heliotrope/io/json.h"

namespace heliotrope::cli {
namespace {

struct EphemerisOptions {
  std::string utc;
  bool json = false;
};

std::array<double, 3> Array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void Run(const EphemerisOptions& options) {
  // A bad instant is a ParameterError naming --utc: the usual usage error (status 2).
  const environment::Instant t = environment::ParseUtc(options.utc, "--utc");
  const environment::BodyStates bodies = environment::GeocentricBodies(t);
  const Eigen::Vector3d sun_from_moon_km = bodies.sun_km - bodies.moon_km;
  const Eigen::Vector3d unit = sun_from_moon_km.normalized();
  const double sun_from_moon_au = sun_from_moon_km.norm() / environment::kAuKm;
  const double tdb_jd = t.tdb_jd1 + t.tdb_jd2;
  if (options.json) {
    const io::Json json = {{"utc", options.utc},
                           {"tdb_jd", tdb_jd},
                           {"sun_km", Array(bodies.sun_km)},
                           {"moon_km", Array(bodies.moon_km)},
                           {"sun_from_moon_unit", Array(unit)},
                           {"sun_distance_from_moon_au", sun_from_moon_au}};
    fmt::print("{}\n", io::WriteJson(json));
    return;
  }
  const Eigen::Vector3d& s = bodies.sun_km;
  const Eigen::Vector3d& m = bodies.moon_km;
  fmt::print("{} UTC = TDB JD {:.6f}; geocentric, ICRF axes\n", options.utc, tdb_jd);
  fmt::print("Sun  from the Earth: ({:.1f}, {:.1f}, {:.1f}) km, {:.6f} AU\n", s.x(), s.y(),
             s.z(), s.norm() / environment::kAuKm);
  fmt::print("Moon from the Earth: ({:.1f}, {:.1f}, {:.1f}) km, {:.1f} km\n", m.x(), m.y(), m.z(),
             m.norm());
  fmt::print("Sun  from the Moon:  ({:.6f}, {:.6f}, {:.6f}), {:.6f} AU\n", unit.x(), unit.y(),
             unit.z(), sun_from_moon_au);
}

}  // namespace

void AddEphemerisCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "ephemeris",
      "The Sun and the Moon from the Earth at a UTC instant, by ERFA (docs/environment.md)");
  auto options = std::make_shared<EphemerisOptions>();
  command->add_option("--utc", options->utc, "ISO 8601 UTC, YYYY-MM-DDThh:mm:ss[.fff]Z")
      ->required();
  command->add_flag("--json", options->json, "Print one JSON object");
  command->callback([options] { Run(*options); });
}

}  // namespace heliotrope::cli

#include "heliotrope/environment/environment.h"

#include <fmt/format.h>

#include <cmath>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/core/parameter_ranges.h"
#include "heliotrope/environment/eclipse.h"
#include "heliotrope/environment/ephemeris.h"
#include "heliotrope/environment/orbit.h"
#include "heliotrope/environment/time_scales.h"

namespace heliotrope::environment {
namespace {

// [d] The UTC Julian dates of 1900-01-01T00:00Z and 2101-01-01T00:00Z: the ephemeris' years.
constexpr double kFirstJd = 2415020.5;
constexpr double kEndJd = 2488434.5;


// The run's start epoch_utc + epoch_offset_s, in 1900..2100.
// Throws ParameterError unless the run's start, epoch_utc + epoch_offset_s, is in 1900..2100.
// UTC alone: every case of a campaign checks it (the scenario is validated with its model),
// so TDB's series is left to RunStart, which only an orbit's environment calls.
void CheckRunStart(const OrbitParams& p) {
  const Instant epoch = ParseUtcOnly(p.epoch_utc, "orbit.epoch_utc");
  const double jd = epoch.utc_jd1 + epoch.utc_jd2 + p.epoch_offset_s / 86400.0;
  if (!(jd >= kFirstJd && jd < kEndJd)) {
    throw ParameterError("orbit.epoch_offset_s", fmt::format("{}", p.epoch_offset_s),
                         fmt::format("an offset that keeps the run's start (orbit.epoch_utc = "
                                     "{} + the offset) in the years 1900..2100",
                                     p.epoch_utc));
  }
}

Instant RunStart(const OrbitParams& p) {
  return AddSeconds(ParseUtc(p.epoch_utc, "orbit.epoch_utc"), p.epoch_offset_s);
}

// The Kepler orbit about the central body, the ephemeris of the run and the eclipse by both
// bodies. N's origin is the central body; the ephemeris is geocentric.
class OrbitEnvironment final : public Environment {
 public:
  OrbitEnvironment(const OrbitParams& p, Body central, double duration_s)
      : central_(central),
        orbit_(p, BodyMuKm3S2(central)),
        offset_s_(p.epoch_offset_s),
        table_(RunStart(p), duration_s) {}

  SunSample At(double t_s) const override {
    const OrbitState state = orbit_.At(offset_s_ + t_s);  // the elements are at epoch_utc
    const BodyStates bodies = table_.At(t_s);
    // The spacecraft from the geocentre, then the Sun, the Moon and the Earth from it.
    const Eigen::Vector3d sc_km =
        central_ == Body::kEarth ? state.r_km : Eigen::Vector3d(bodies.moon_km + state.r_km);
    const Eigen::Vector3d sun_km = bodies.sun_km - sc_km;
    const Eigen::Vector3d moon_km = central_ == Body::kMoon
                                        ? Eigen::Vector3d(-state.r_km)
                                        : Eigen::Vector3d(bodies.moon_km - sc_km);
    const Eigen::Vector3d earth_km = -sc_km;
    const double sun_distance_km = sun_km.norm();
    const Occultation shadow = Occult(sun_km, moon_km, earth_km);
    SunSample sample;
    sample.sun_N = sun_km / sun_distance_km;
    sample.distance_au = sun_distance_km / kAuKm;
    sample.fraction = shadow.fraction;
    sample.occulting = shadow.occulting;
    sample.r_N_km = state.r_km;
    sample.moon_km = moon_km;
    sample.earth_km = earth_km;
    return sample;
  }

 private:
  Body central_;
  KeplerOrbit orbit_;
  double offset_s_;
  EphemerisTable table_;
};

}  // namespace

std::string_view BodyName(Body body) {
  switch (body) {
    case Body::kMoon:
      return "moon";
    case Body::kEarth:
      return "earth";
    case Body::kNone:
      break;
  }
  return "none";
}

Body CentralBody(const OrbitParams& params) {
  for (Body body : {Body::kNone, Body::kMoon, Body::kEarth}) {
    if (params.central_body == BodyName(body)) return body;
  }
  throw ParameterError("orbit.central_body", fmt::format("\"{}\"", params.central_body),
                       "\"none\" (the fixed Sun), \"moon\" or \"earth\"");
}

void ValidateOrbitParams(const OrbitParams& params) {
  sim::CheckRanges(sim::Group::kOrbit, &params, "orbit.");
  const Body central = CentralBody(params);
  CheckRunStart(params);
  if (central == Body::kNone) return;
  const double periapsis_km = params.semi_major_axis_km * (1.0 - params.eccentricity);
  if (!(periapsis_km > BodyRadiusKm(central))) {
    throw ParameterError(
        "orbit.semi_major_axis_km", fmt::format("{}", params.semi_major_axis_km),
        fmt::format("a periapsis a (1 - e) above the {}'s surface: a > {} km / (1 - e) = {:.3f} "
                    "km (e = {})",
                    central == Body::kMoon ? "Moon" : "Earth", BodyRadiusKm(central),
                    BodyRadiusKm(central) / (1.0 - params.eccentricity), params.eccentricity));
  }
}

std::shared_ptr<const Environment> MakeEnvironment(const OrbitParams& params, double duration_s) {
  ValidateOrbitParams(params);
  return MakeEnvironmentUnchecked(params, duration_s);
}

std::shared_ptr<const Environment> MakeEnvironmentUnchecked(const OrbitParams& params,
                                                            double duration_s) {
  const Body central = CentralBody(params);
  if (central == Body::kNone) return nullptr;
  return std::make_shared<const OrbitEnvironment>(params, central, duration_s);
}

}  // namespace heliotrope::environment

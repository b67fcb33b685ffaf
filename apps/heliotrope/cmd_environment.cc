// `heliotrope environment`: the world along the configured orbit, with no attitude
// (docs/environment.md): where the spacecraft is, where the Sun is seen from it, how far, and
// how much of its disc the Moon or the Earth hides, sampled every --step-s.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "apps/heliotrope/common.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/environment/orbit.h"
#include "heliotrope/io/json.h"

namespace heliotrope::cli {
namespace {

namespace env = environment;

constexpr std::string_view kHeader =
    "t_s,r_x_km,r_y_km,r_z_km,sun_x,sun_y,sun_z,sun_distance_au,sun_fraction,occulting_body\n";
constexpr double kMaxSamples = 1e7;

struct EnvironmentOptions {
  ConfigOptions config;
  std::optional<double> duration_s;
  double step_s = 10.0;
  std::optional<std::string> out;
  bool json = false;
};

// The time in sunlight (fraction 1), penumbra (0 < fraction < 1) and umbra (0) over the
// duration, and the number of eclipses: runs of samples with fraction < 1 (one under way at
// the start counts). Where the shadow begins or ends between two samples its time is found by
// bisection (to 1 ms), so the times do not depend on the step as long as no sunlit or shadowed
// phase is shorter than the step.
struct Summary {
  double period_s = 0.0, sunlit_s = 0.0, penumbra_s = 0.0, umbra_s = 0.0;
  long eclipses = 0;
};

bool InShadow(const env::SunSample& s) { return s.fraction < 1.0; }
bool InUmbra(const env::SunSample& s) { return s.fraction <= 0.0; }

// [s] How long `in(world.At(t))` holds over [t0, t1], given its value at both ends.
template <typename Pred>
double TimeWhere(const env::Environment& world, Pred in, double t0, bool in0, double t1,
                 bool in1) {
  if (in0 == in1) return in0 ? t1 - t0 : 0.0;
  double lo = t0, hi = t1;  // in(lo) == in0, in(hi) == in1
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (in(world.At(mid)) == in0 ? lo : hi) = mid;
  }
  const double crossing = 0.5 * (lo + hi);
  return in0 ? crossing - t0 : t1 - crossing;
}

// Adds the step from `a` (at t0) to `b` (at t1).
void Add(Summary& sum, const env::Environment& world, double t0, const env::SunSample& a,
         double t1, const env::SunSample& b) {
  const double shadow = TimeWhere(world, InShadow, t0, InShadow(a), t1, InShadow(b));
  const double umbra = TimeWhere(world, InUmbra, t0, InUmbra(a), t1, InUmbra(b));
  sum.sunlit_s += (t1 - t0) - shadow;
  sum.penumbra_s += shadow - umbra;
  sum.umbra_s += umbra;
  if (InShadow(b) && !InShadow(a)) ++sum.eclipses;
}

std::string Row(double t, const env::SunSample& s) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{}\n", t, s.r_N_km.x(), s.r_N_km.y(),
                     s.r_N_km.z(), s.sun_N.x(), s.sun_N.y(), s.sun_N.z(), s.distance_au,
                     s.fraction, env::BodyName(s.occulting));
}

// The orbit of the configuration, or a UsageError when it has none.
env::OrbitParams OrbitOf(const io::Config& config) {
  const env::OrbitParams& orbit = config.scenario.orbit;
  if (env::CentralBody(orbit) == env::Body::kNone) {
    throw UsageError(
        "the configuration has no orbit (orbit.central_body = \"none\": the Sun fixed, never "
        "hidden); set orbit.central_body = \"moon\" or \"earth\", e.g. --set "
        "orbit.central_body=moon");
  }
  return orbit;
}

void CheckTimes(double duration_s, double step_s) {
  if (!(std::isfinite(duration_s) && duration_s > 0.0 && duration_s <= sim::kMaxTimeS)) {
    throw UsageError(fmt::format(
        "--duration-s {} is not allowed: a number of seconds > 0 and at most {:.0f}", duration_s,
        sim::kMaxTimeS));
  }
  if (!(std::isfinite(step_s) && step_s > 0.0 && duration_s / step_s <= kMaxSamples)) {
    throw UsageError(fmt::format(
        "--step-s {} is not allowed: a number of seconds > 0, at least the duration / {:.0f} "
        "({} s)",
        step_s, kMaxSamples, duration_s / kMaxSamples));
  }
}

void Run(const EnvironmentOptions& options) {
  const io::Config config = Load(options.config);
  const env::OrbitParams orbit = OrbitOf(config);
  Summary sum;
  sum.period_s = env::KeplerOrbit(orbit, env::BodyMuKm3S2(env::CentralBody(orbit))).period_s();
  const double duration_s = options.duration_s.value_or(sum.period_s);
  CheckTimes(duration_s, options.step_s);
  if (options.out) CheckOutputFile(*options.out);
  const auto world = env::MakeEnvironment(orbit, duration_s);
  std::optional<AtomicFile> csv;
  if (options.out) csv.emplace(*options.out);
  std::string rows(kHeader);
  double t_prev = 0.0;
  env::SunSample prev = world->At(0.0);
  sum.eclipses = InShadow(prev) ? 1 : 0;
  for (long k = 0;; ++k) {  // samples at k * step, and at the end
    const double t = std::min(static_cast<double>(k) * options.step_s, duration_s);
    const env::SunSample s = k == 0 ? prev : world->At(t);
    if (k > 0) Add(sum, *world, t_prev, prev, t, s);
    if (csv) rows += Row(t, s);
    if (csv && rows.size() > (1u << 20)) csv->Write(std::exchange(rows, std::string()));
    if (t >= duration_s) break;
    t_prev = t;
    prev = s;
  }
  if (csv) {
    csv->Write(rows);
    csv->Commit();
  }
  if (options.json) {
    fmt::print("{}\n", io::WriteJson({{"period_s", sum.period_s},
                                      {"sunlit_s", sum.sunlit_s},
                                      {"penumbra_s", sum.penumbra_s},
                                      {"umbra_s", sum.umbra_s},
                                      {"eclipses", sum.eclipses}}));
    return;
  }
  fmt::print("orbit about the {}: period {:.1f} s; over {:.1f} s (sampled every {} s): sunlit "
             "{:.1f} s, penumbra {:.1f} s, umbra {:.1f} s, {} eclipse{}\n",
             orbit.central_body, sum.period_s, duration_s, options.step_s, sum.sunlit_s,
             sum.penumbra_s, sum.umbra_s, sum.eclipses, sum.eclipses == 1 ? "" : "s");
  if (options.out) fmt::print("wrote {}\n", *options.out);
}

}  // namespace

void AddEnvironmentCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "environment",
      "The environment along the configured orbit, no attitude: position, Sun direction and "
      "distance, eclipse (docs/environment.md)");
  auto options = std::make_shared<EnvironmentOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--duration-s", options->duration_s,
                      "Seconds from the run's start (default: one orbital period)");
  command->add_option("--step-s", options->step_s, "Sample step in seconds (default 10)");
  command->add_option("--out", options->out, "CSV file, one row per sample");
  command->add_flag("--json", options->json,
                    "Print the summary as one JSON object: period_s, sunlit_s, penumbra_s, "
                    "umbra_s, eclipses");
  command->callback([options] { Run(*options); });
}

}  // namespace heliotrope::cli

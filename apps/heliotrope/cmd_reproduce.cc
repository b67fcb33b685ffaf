// `heliotrope reproduce`: fits what the paper leaves unpublished to the figures it prints
// (docs/studies.md, "Reproducing the paper"): α_M from its error maps' band peaks (Figs. 6-7),
// then its test turn's start from the turn's largest errors (Figs. 9-10), and prints the values
// that scenarios/paper2019.toml holds; then measures the readings of the paper's recovery
// against the shape of its Figs. 6-7.

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/summaries.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/paper_fit.h"
#include "heliotrope/study/paper_readings.h"

namespace heliotrope::cli {
namespace {

struct ReproduceOptions {
  ConfigOptions config;
  std::string part = "all";
  int threads = DefaultThreads();
  study::BandGrid band;
  study::TurnFitGrid turn;
  study::ReadingsGrid readings;
  double edge_alpha_min_deg = 85.0;
};

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void PrintSensorFit(const study::AlphaMFit& fit, const study::BandGrid& grid, double wall_s) {
  const auto& a = fit.peaks.alpha_err;
  const auto& p = fit.peaks.phi_err;
  fmt::print(
      "1. alpha_M, from the band peaks of Figs. 6-7 (the paper: up to {} deg in alpha and {} deg "
      "in phi, in alpha_M .. alpha_M + {} deg)\n"
      "   alpha_M = {:.3f} deg: band peak alpha error {:.3f} deg (at alpha = {:.3f} deg, phi = {} "
      "deg), band peak phi error {:.3f} deg (at alpha = {:.3f} deg, phi = {} deg)\n"
      "   sharpness: per degree of alpha_M the band peaks move {:+.2f} deg in alpha and {:+.2f} "
      "deg in phi\n"
      "   alpha_gr = {:.4f} deg (beta is not fitted)\n"
      "   eps_PR from {:.2f} deg (no single lit face up to alpha_gr; above beta) to 90 deg: band "
      "peaks {:.3f} .. {:.3f} deg in alpha, {:.3f} .. {:.3f} deg in phi: eps_PR is not fitted\n"
      "   (bisection in {} steps to 1e-4 deg; band grid alpha step {} deg, phi step {} deg; "
      "{:.1f} s wall)\n\n",
      study::kPaperBandAlphaErrDeg, study::kPaperBandPhiErrDeg, study::kPaperBandWidthDeg,
      fit.alpha_m_deg, RadToDeg(a.value), a.alpha_deg, a.phi_deg, RadToDeg(p.value), p.alpha_deg,
      p.phi_deg, fit.alpha_err_per_deg, fit.phi_err_per_deg, fit.alpha_gr_deg, fit.eps_min_deg,
      fit.eps_alpha_err_min_deg, fit.eps_alpha_err_max_deg, fit.eps_phi_err_min_deg,
      fit.eps_phi_err_max_deg, fit.iterations, grid.alpha_step_deg, grid.phi_step_deg, wall_s);
}

void PrintTurnFit(const char* what, const study::TurnFit& fit) {
  const auto& f = fit.figures;
  fmt::print(
      "   {}: alpha0 = {} deg, phi0 = {} deg: largest recovery errors {:.2f} deg in alpha, {:.2f} "
      "deg in phi; {} (acquisition {} s); misfit {:.2f} (<= 1: within 2 deg of both)\n"
      "      sharpness: {}per degree of phi0 {:+.2f} (alpha) {:+.2f} (phi) deg; {} turns flown\n",
      what, fit.alpha0_deg, fit.phi0_deg, f.alpha_err_deg, f.phi_err_deg,
      f.success ? "succeeds" : "fails", f.acquisition_s, fit.misfit,
      fit.alpha_err_per_alpha0
          ? fmt::format("per degree of alpha0 the errors move {:+.2f} (alpha) {:+.2f} (phi) deg, ",
                        *fit.alpha_err_per_alpha0, *fit.phi_err_per_alpha0)
          : std::string("per degree of alpha0 not measured (one alpha0 in the grid), "),
      fit.alpha_err_per_phi0, fit.phi_err_per_phi0, fit.runs);
}

bool Runs(const ReproduceOptions& options, const char* part) {
  return options.part == "all" || options.part == part;
}

// Fits α_M; returns it as the scenario holds it, to 0.01°.
double RunSensorFit(const ReproduceOptions& options, const sensor::PyramidSensorParams& sensor) {
  const auto start = std::chrono::steady_clock::now();
  study::AlphaMFit fit;
  try {
    fit = study::FitAlphaM(sensor, DegToRad(study::kPaperBandAlphaErrDeg), options.band,
                           options.threads);
  } catch (const ParameterError& e) {
    if (e.field() != "target_alpha_err_rad" && e.field() != "alpha_m") throw;
    throw UsageError(fmt::format(
        "alpha_M cannot be fitted for this sensor (beta = {} deg, eps_PR = {} deg): no alpha_M "
        "between alpha_gr + 0.5 deg and 85 deg gives the paper's {} deg band peak in alpha ({})",
        RadToDeg(sensor.beta), RadToDeg(sensor.eps_pr), study::kPaperBandAlphaErrDeg, e.what()));
  }
  PrintSensorFit(fit, options.band, Seconds(start));
  return std::round(fit.alpha_m_deg * 100.0) / 100.0;
}

void RunTurnFit(const ReproduceOptions& options, const sim::Scenario& base) {
  const auto start = std::chrono::steady_clock::now();
  fmt::print("2. the test turn's start, from Figs. 9-10 (the paper: largest errors ~{} deg in "
             "alpha, ~{} deg in phi), alpha_M = {} deg, the paper's recovery\n",
             study::kPaperTurnAlphaErrDeg, study::kPaperTurnPhiErrDeg,
             RadToDeg(base.sensor.alpha_m));
  PrintTurnFit("best start",
               study::FitTestTurn(base, study::kPaperTurnAlphaErrDeg, study::kPaperTurnPhiErrDeg,
                                  options.turn, options.threads));
  study::TurnFitGrid edge = options.turn;
  edge.alpha_min_deg = std::max(edge.alpha_min_deg, options.edge_alpha_min_deg);
  PrintTurnFit(fmt::format("best start with alpha0 >= {} deg (the Sun entering the field, as "
                           "after a search)",
                           edge.alpha_min_deg)
                   .c_str(),
               study::FitTestTurn(base, study::kPaperTurnAlphaErrDeg, study::kPaperTurnPhiErrDeg,
                                  edge, options.threads));
  fmt::print("   ({:.1f} s wall)\n\n", Seconds(start));
}

void RunReadings(const ReproduceOptions& options, const sensor::PyramidSensorParams& sensor) {
  const auto start = std::chrono::steady_clock::now();
  const double alpha_m_deg = RadToDeg(sensor.alpha_m);
  fmt::print("3. readings of the paper's recovery against its Figs. 6-7 (docs/studies.md, "
             "\"Readings of the paper\"), alpha_M = {} deg; maps swept outward over alpha {} .. "
             "90 deg by {} deg, phi by {} deg\n",
             alpha_m_deg, options.readings.alpha_min_deg, options.readings.alpha_step_deg,
             options.readings.phi_step_deg);
  const auto results =
      study::ExploreReadings(sensor::PyramidSensor(sensor), options.readings, options.threads);
  fmt::print("{}   ({:.1f} s wall)\n\n", ReadingsText(results, alpha_m_deg), Seconds(start));
}

void Run(const ReproduceOptions& options) {
  const io::Config config = Load(options.config);
  sim::Scenario base = config.scenario;
  const auto& s = config.sensor;
  fmt::print("sensor: beta = {:.4f} deg, alpha_M = {:.3f} deg (configured), eps_PR = {} deg; "
             "initial rate ({}, {}, {}) deg/s; {} thread{}\n\n",
             RadToDeg(s.beta), RadToDeg(s.alpha_m), RadToDeg(s.eps_pr),
             RadToDeg(base.w_NB_B.x()), RadToDeg(base.w_NB_B.y()), RadToDeg(base.w_NB_B.z()),
             options.threads, options.threads == 1 ? "" : "s");
  // The turn and the readings take the fitted α_M when the sensor is fitted too.
  if (Runs(options, "sensor")) base.sensor.alpha_m = DegToRad(RunSensorFit(options, s));
  if (Runs(options, "turn")) RunTurnFit(options, base);
  if (Runs(options, "readings")) RunReadings(options, base.sensor);
  if (options.part == "readings") return;
  fmt::print(
      "scenarios/paper2019.toml holds the values of `heliotrope reproduce` with the default "
      "configuration and grids, rounded; check them with\n"
      "  heliotrope errmap --config scenarios/paper2019.toml --estimator paper\n"
      "  heliotrope simulate --config scenarios/paper2019.toml --estimator paper --json\n");
}

// The check of a degree option: a finite number in [lo, hi] (CLI11's Range lets NaN through).
CLI::Validator DegreesIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (!text.empty() && *end == '\0' && std::isfinite(value) && value >= lo && value <= hi) {
          return "";
        }
        return fmt::format("'{}' is not allowed: a number of degrees in [{}, {}]", text, lo, hi);
      },
      fmt::format("{}..{}", lo, hi));
}

}  // namespace

void AddReproduceCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "reproduce",
      "Fit alpha_M and the test turn's start, which the paper does not publish, to the figures it "
      "prints (Figs. 6-7 and 9-10): the values of scenarios/paper2019.toml; and measure the "
      "readings of its recovery against Figs. 6-7");
  auto options = std::make_shared<ReproduceOptions>();
  AddConfigOptions(*command, options->config);
  command
      ->add_option("--part", options->part,
                   "all (default), sensor (alpha_M only), turn (the start only, with the "
                   "configured alpha_M) or readings (the readings of the paper's recovery, with "
                   "the configured alpha_M)")
      ->check(CLI::IsMember({"all", "sensor", "turn", "readings"}));
  command->add_option("--band-alpha-step", options->band.alpha_step_deg,
                      "[deg] alpha step of the band's error map, dividing 4 (default 0.01)")
      ->check(DegreesIn(1e-3, 1.0));
  command->add_option("--band-phi-step", options->band.phi_step_deg,
                      "[deg] phi step of the band's error map (default 0.05)")
      ->check(DegreesIn(1e-2, 45.0));
  command->add_option("--turn-alpha-min", options->turn.alpha_min_deg,
                      "[deg] smallest alpha0 searched (default 60)")
      ->check(DegreesIn(1e-4, 89.9));
  command->add_option("--turn-coarse-step", options->turn.coarse_alpha_step_deg,
                      "[deg] coarse alpha0 step (default 1; the phi0 step is 5)")
      ->check(DegreesIn(0.1, 30.0));
  command->add_option("--turn-fine-step", options->turn.fine_step_deg,
                      "[deg] fine step of both angles around the best coarse starts (default 0.1)")
      ->check(DegreesIn(0.01, 5.0));
  command->add_option("--readings-alpha-step", options->readings.alpha_step_deg,
                      "[deg] alpha step of the readings' maps (default 0.1)")
      ->check(DegreesIn(0.01, 10.0));
  command->add_option("--readings-phi-step", options->readings.phi_step_deg,
                      "[deg] phi step of the readings' maps (default 0.1)")
      ->check(DegreesIn(0.01, 360.0));
  AddThreadsOption(*command, options->threads);
  command->callback([options] { Run(*options); });
}

}  // namespace heliotrope::cli

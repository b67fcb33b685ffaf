// `heliotrope compare`: the estimators side by side, per band of α, ideal and with noise
// and ADC quantisation.

#include <fmt/format.h>

#include <iterator>

#include "apps/heliotrope/common.h"
#include "heliotrope/study/compare.h"

namespace heliotrope::cli {
namespace {

struct CompareCliOptions {
  ConfigOptions config;
  study::CompareOptions compare;
  std::optional<std::string> out;
};

void Run(const CompareCliOptions& o) {
  const sensor::PyramidSensor sensor(Load(o.config).sensor);
  if (o.out) CheckOutputFile(*o.out);
  const auto rows = study::CompareEstimators(sensor, SingleReadingEstimatorNames(), o.compare);
  std::string csv =
      "estimator,condition,alpha_lo_deg,alpha_hi_deg,points,max_err_deg,p95_err_deg\n";
  std::string table = fmt::format("{:<9} {:<6} {:>15} {:>8} {:>12} {:>12}\n", "estimator", "cond.",
                                  "alpha band [deg]", "points", "max [deg]", "p95 [deg]");
  for (const auto& r : rows) {
    fmt::format_to(std::back_inserter(csv), "{},{},{},{},{},{},{}\n", r.estimator, r.condition,
                   r.alpha_lo_deg, r.alpha_hi_deg, r.points, r.max_err_deg, r.p95_err_deg);
    table += fmt::format("{:<9} {:<6} {:>7.2f}-{:<7.2f} {:>8} {:>12.6f} {:>12.6f}\n", r.estimator,
                         r.condition, r.alpha_lo_deg, r.alpha_hi_deg, r.points, r.max_err_deg,
                         r.p95_err_deg);
  }
  table += fmt::format(
      "(\"{}\" needs the gyro and a history: for one reading it is \"model\"; see simulate "
      "and campaign. "
      "noisy: sigma {} I_max, {}-bit ADC, readings below 3 sigma read 0)\n",
      kHistoryEstimator, o.compare.noise, o.compare.adc_bits);
  if (o.out) {
    WriteFileAtomically(*o.out, csv);
    fmt::print("{}wrote {}\n", table, *o.out);
  } else {
    fmt::print("{}", table);
  }
}

}  // namespace

void AddCompareCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "compare",
      "Estimators side by side: largest and 95th-percentile angle error per band of alpha, "
      "ideal and with noise and ADC");
  auto o = std::make_shared<CompareCliOptions>();
  o->compare.threads = DefaultThreads();
  AddConfigOptions(*command, o->config);
  command->add_option("--noise", o->compare.noise,
                      "[x I_max] noise sigma of the noisy condition (default 0.002)");
  command
      ->add_option("--adc-bits", o->compare.adc_bits,
                   "ADC bits of the noisy condition (default 12; 0: none)")
      ->check(IntegerIn(0, 24, "(0: no ADC)"));
  command->add_option("--alpha-step", o->compare.alpha_step_deg,
                      "[deg] alpha grid step over [0, 90) (default 0.5)");
  command->add_option("--phi-step", o->compare.phi_step_deg,
                      "[deg] azimuth grid step (default 0.5)");
  command->add_option("--seed", o->compare.seed, "Seed of the noise draws (default 1)")
      ->check(IntegerIn(0, io::kMaxSeed));
  AddThreadsOption(*command, o->compare.threads);
  command->add_option("--out", o->out, "CSV file to write");
  command->callback([o] { Run(*o); });
}

}  // namespace heliotrope::cli

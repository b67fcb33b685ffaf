// The two studies of the paper's section on the sensor (Figs. 4-7):
//   `heliotrope characteristic`: the Sun moving in the XZ plane (Figs. 4 and 5);
//   `heliotrope errmap`: the largest recovery errors over azimuth, per α (Figs. 6 and 7);
//   `heliotrope studies`: both, into a folder, with their summaries (the main job for now).

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/summaries.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/study_csv.h"
#include "heliotrope/study/characteristic.h"
#include "heliotrope/study/error_map.h"
#include "heliotrope/study/paper_figures.h"

namespace heliotrope::cli {
namespace {

struct CharacteristicOptions {
  ConfigOptions config;
  double step_deg = 0.1;
  std::optional<std::string> out;
};

struct ErrmapOptions {
  ConfigOptions config;
  study::ErrorMapGrid grid;
  int threads = DefaultThreads();
  std::optional<std::string> out;
};

struct StudiesOptions {
  ConfigOptions config;
  std::string estimator = "paper";  // the paper's Figs. 6-7 are of its own recovery
  std::string out = "results";
  int threads = DefaultThreads();
};

// Without --out the CSV goes to stdout and the summary to stderr, so the CSV can be piped.
void Emit(const std::optional<std::string>& out, const std::string& csv,
          const std::string& summary) {
  if (out) {
    WriteFileAtomically(*out, csv);
    fmt::print("wrote {}\n{}", *out, summary);
  } else {
    fmt::print("{}", csv);
    fmt::print(stderr, "{}", summary);
  }
}

// The largest errors in the band α_M … α_M + 4°, where the paper puts its peaks (Figs. 6-7),
// when the map reaches into it.
std::string BandPeaksText(const sensor::PyramidSensor& sensor,
                          const std::vector<study::ErrorMapRow>& rows) {
  const double alpha_m_deg = RadToDeg(sensor.params().alpha_m);
  const study::BandPeaks band = study::PeaksInBand(rows, alpha_m_deg);
  if (band.rows_in_band == 0) return "";
  return fmt::format(
      "in the band alpha_M .. alpha_M + {} = {} .. {} deg ({} rows): peak alpha error {:.3f} deg "
      "at alpha = {} deg, phi = {} deg; peak phi error {:.3f} deg at alpha = {} deg, phi = {} deg "
      "(the paper, Figs. 6-7: up to {} and {} deg)\n",
      study::kPaperBandWidthDeg, alpha_m_deg, alpha_m_deg + study::kPaperBandWidthDeg,
      band.rows_in_band, RadToDeg(band.alpha_err.value), band.alpha_err.alpha_deg,
      band.alpha_err.phi_deg, RadToDeg(band.phi_err.value), band.phi_err.alpha_deg,
      band.phi_err.phi_deg, study::kPaperBandAlphaErrDeg, study::kPaperBandPhiErrDeg);
}

struct ErrmapRun {
  std::vector<study::ErrorMapRow> rows;
  std::string summary;
};

ErrmapRun RunErrmap(const sensor::PyramidSensor& sensor, std::string_view estimator_name,
                    const study::ErrorMapGrid& grid, int threads) {
  const auto estimator = estimation::MakeEstimator(estimator_name, sensor);
  const auto start = std::chrono::steady_clock::now();
  ErrmapRun run;
  run.rows = study::ComputeErrorMap(sensor, *estimator, grid, threads);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t n_phi = static_cast<std::size_t>(study::CountBelow(360.0, grid.phi_step_deg));
  run.summary = fmt::format(
      "errmap: {} alpha x {} phi = {:.3g} points (alpha {}..{} step {}, phi step {} deg), "
      "estimator {}, {} thread{}, {:.3f} s wall\n",
      run.rows.size(), n_phi, static_cast<double>(run.rows.size() * n_phi), grid.alpha_min_deg,
      grid.alpha_max_deg, grid.alpha_step_deg, grid.phi_step_deg, estimator->name(), threads,
      threads == 1 ? "" : "s", wall_s);
  run.summary += ErrorMapSummaryText(sensor, study::SummarizeErrorMap(run.rows));
  run.summary += BandPeaksText(sensor, run.rows);
  return run;
}

}  // namespace

void AddCharacteristicCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "characteristic",
      "K*cos(eps1) and i1 - i2 for the Sun moving in the sensor's XZ plane (Figs. 4 and 5)");
  auto options = std::make_shared<CharacteristicOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--step", options->step_deg,
                      "[deg] step of the signed angle alpha (default 0.1)");
  command->add_option("--out", options->out, "CSV file to write (default: stdout)");
  command->callback([options] {
    const sensor::PyramidSensor sensor(Load(options->config).sensor);
    if (options->out) CheckOutputFile(*options->out);
    const auto rows = study::ComputeCharacteristic(sensor, options->step_deg);
    Emit(options->out, io::CharacteristicCsv(rows),
         CharacteristicSummaryText(sensor, study::SummarizeCharacteristic(rows)));
  });
}

void AddErrmapCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "errmap", "Largest recovery errors over azimuth, for each alpha (Figs. 6 and 7)");
  auto options = std::make_shared<ErrmapOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--alpha-min", options->grid.alpha_min_deg, "[deg] first alpha (default 60)");
  command->add_option("--alpha-max", options->grid.alpha_max_deg,
                      "[deg] alpha stays below this (default 90)");
  command->add_option("--alpha-step", options->grid.alpha_step_deg,
                      "[deg] alpha step (default 0.1)");
  command->add_option("--phi-step", options->grid.phi_step_deg,
                      "[deg] azimuth step over [0, 360) (default 0.1)");
  AddEstimatorOption(*command, options->config);
  AddThreadsOption(*command, options->threads);
  command->add_option("--out", options->out, "CSV file to write (default: stdout)");
  command->callback([options] {
    const io::Config config = Load(options->config);
    const sensor::PyramidSensor sensor(config.sensor);
    if (options->out) CheckOutputFile(*options->out);
    const ErrmapRun run = RunErrmap(sensor, config.estimator_name, options->grid, options->threads);
    Emit(options->out, io::ErrorMapCsv(run.rows), run.summary);
  });
}

void AddStudiesCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "studies",
      "Run the characteristic and the error map with the configured sensor, write both CSVs "
      "into --out, and print what they show against the paper's claims");
  auto options = std::make_shared<StudiesOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--out", options->out,
                      "Folder for characteristic.csv and errmap.csv (default results)");
  AddThreadsOption(*command, options->threads);
  command
      ->add_option("--estimator", options->estimator,
                   "Estimator of the error map (default paper, as in the paper's Figs. 6-7)")
      ->check(EstimatorValidator());
  command->callback([options] {
    const io::Config config = Load(options->config);
    const sensor::PyramidSensor sensor(config.sensor);
    CountNewFilesAsOutputs();  // a failed run leaves no characteristic.csv without errmap.csv
    EnsureFolder(options->out);
    const auto& p = config.sensor;
    fmt::print("sensor: beta = {} deg, alpha_M = {} deg, eps_PR = {} deg, I_max = {}\n\n",
               RadToDeg(p.beta), RadToDeg(p.alpha_m), RadToDeg(p.eps_pr), p.i_max);

    const auto characteristic = study::ComputeCharacteristic(sensor, 0.1);
    const std::string characteristic_path = options->out + "/characteristic.csv";
    WriteFileAtomically(characteristic_path, io::CharacteristicCsv(characteristic));
    fmt::print("Characteristic (Figs. 4, 5): heliotrope characteristic --step 0.1 --out {}\n{}\n",
               characteristic_path,
               CharacteristicSummaryText(sensor, study::SummarizeCharacteristic(characteristic)));

    const study::ErrorMapGrid grid;  // 60..90 deg, 0.1 x 0.1 deg
    const ErrmapRun run = RunErrmap(sensor, options->estimator, grid, options->threads);
    const std::string errmap_path = options->out + "/errmap.csv";
    WriteFileAtomically(errmap_path, io::ErrorMapCsv(run.rows));
    fmt::print("Error map (Figs. 6, 7): heliotrope errmap --estimator {} --out {}\n{}",
               options->estimator, errmap_path, run.summary);
  });
}

}  // namespace heliotrope::cli

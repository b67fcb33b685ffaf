// `heliotrope recover`: the Sun direction from four currents (docs/specification.md §3).

#include <fmt/format.h>

#include "apps/heliotrope/common.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/json.h"
#include "heliotrope/io/recovery.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::cli {
namespace {

struct RecoverOptions {
  ConfigOptions config;
  std::string currents;
  bool json = false;
};

sensor::Currents ParseCurrents(const std::string& text) {
  const auto values = io::ParseNumberList(text, 4);
  if (!values)
    throw UsageError(fmt::format("--currents '{}' is not four numbers i1,i2,i3,i4", text));
  return {(*values)[0], (*values)[1], (*values)[2], (*values)[3]};
}

void PrintRecovery(const io::Recovery& r, std::string_view estimator, const std::string& reason) {
  const estimation::SunEstimate& e = r.estimate;
  if (e.ok()) {
    const Eigen::Vector3d& s = e.sun_S;
    fmt::print("status ok ({} estimator), {} lit face{}\n", estimator, e.lit,
               e.lit == 1 ? "" : "s");
    fmt::print("sun_S = ({}, {}, {})\nalpha = {} deg, phi = {} deg\n", s.x(), s.y(), s.z(),
               RadToDeg(e.alpha()), RadToDeg(e.phi()));
    fmt::print("the sensor model there misses the currents by {:.3g} I_max\n", r.residual);
  } else if (!r.bad_input) {
    fmt::print("status {}: {}\n", estimation::StatusName(e.status), reason);
  }
}

void Run(const RecoverOptions& options) {
  const io::Config config = Load(options.config);
  const sensor::Currents currents = ParseCurrents(options.currents);
  const io::Recoverer recoverer(config);
  const io::Recovery r = recoverer.Recover(currents);
  const std::string reason = recoverer.Reason(r, currents);
  if (options.json) {
    fmt::print("{}\n", io::WriteJson(io::RecoveryJson(r, reason)));
  } else {
    PrintRecovery(r, recoverer.estimator_name(), reason);
  }
  if (r.bad_input) {
    throw UsageError(
        fmt::format("--currents: {} ({})", reason, estimation::StatusName(r.estimate.status)));
  }
}

}  // namespace

void AddRecoverCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "recover",
      "The Sun direction in the sensor frame from four currents (docs/specification.md section 3)");
  auto options = std::make_shared<RecoverOptions>();
  AddConfigOptions(*command, options->config);
  command
      ->add_option(
          "--currents", options->currents,
          "i1,i2,i3,i4 in the unit of sensor.i_max (nan and inf are judged, not parsed away)")
      ->required();
  AddEstimatorOption(*command, options->config);
  command->add_flag("--json", options->json, "Print one JSON object");
  command->callback([options] { Run(*options); });
}

}  // namespace heliotrope::cli

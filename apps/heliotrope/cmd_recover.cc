// `heliotrope recover`: the Sun direction from four currents (docs/specification.md §3).

#include <fmt/format.h>

#include "apps/heliotrope/common.h"
#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/json.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::cli {
namespace {

struct RecoverOptions {
  ConfigOptions config;
  std::string currents;
  bool json = false;
};

// An estimate of four currents, with what is said about it.
struct Recovery {
  std::string estimator;  ///< the estimator's own name
  estimation::SunEstimate estimate;
  std::string reason;  ///< DescribeStatus
  double residual;     ///< [x I_max] how far the model is from the currents (see Recover)
  bool bad_input;      ///< readings no sensor gives (not "no Sun", not "inconsistent")
};

sensor::Currents ParseCurrents(const std::string& text) {
  const auto values = io::ParseNumberList(text, 4);
  if (!values)
    throw UsageError(fmt::format("--currents '{}' is not four numbers i1,i2,i3,i4", text));
  return {(*values)[0], (*values)[1], (*values)[2], (*values)[3]};
}

Recovery Recover(const io::Config& config, const sensor::Currents& currents) {
  const sensor::PyramidSensor sensor(config.sensor);
  // Readings come from a real sensor: judge them by the tolerance its specified errors need
  // (the campaign's), not the ideal sensor's.
  const double tolerance = campaign::DispersedConsistencyTolerance(
      config.scenario.consistency_tolerance, config.dispersion);
  const auto estimator = estimation::MakeEstimator(config.estimator_name, sensor, tolerance);
  Recovery r{std::string(estimator->name()), estimator->Estimate(currents), "", 0.0, false};
  r.reason = estimation::DescribeStatus(r.estimate, currents, sensor.params().i_max, tolerance);
  const bool inconsistent = r.estimate.status == estimation::EstimateStatus::kInconsistent;
  // How well the answer fits (the estimators that fit the model know; for the others it is
  // computed here): the best fit's miss when inconsistent, nothing for the other statuses.
  r.residual = r.estimate.ok() ? estimation::ModelResidual(sensor, currents, r.estimate.sun_S)
                               : r.estimate.residual;
  r.bad_input =
      !r.estimate.ok() && r.estimate.status != estimation::EstimateStatus::kNoSun && !inconsistent;
  return r;
}

io::Json Vector(const Eigen::Vector3d& v) { return io::Json::array({v.x(), v.y(), v.z()}); }

io::Json RecoveryJson(const Recovery& r) {
  const estimation::SunEstimate& e = r.estimate;
  if (!e.ok()) {
    const bool inconsistent = e.status == estimation::EstimateStatus::kInconsistent;
    return {{"sun_s", nullptr},
            {"alpha_deg", nullptr},
            {"phi_deg", nullptr},
            {"lit", e.lit},
            {"status", std::string(estimation::StatusName(e.status))},
            {"residual", inconsistent ? io::Json(r.residual) : io::Json(nullptr)},
            {"reason", r.reason}};
  }
  io::Json json = {{"sun_s", Vector(e.sun_S)},
                   {"alpha_deg", RadToDeg(e.alpha())},
                   {"phi_deg", RadToDeg(e.phi())},
                   {"lit", e.lit},
                   {"status", "ok"},
                   {"residual", r.residual}};
  if (e.n_candidates > 0) {  // estimators that know the other fits add them (not the paper's)
    json["unique"] = e.unique;
    json["spread_deg"] = RadToDeg(e.spread_rad);
    io::Json& list = json["candidates"] = io::Json::array();
    for (int k = 0; k < e.n_candidates; ++k)
      list.push_back(Vector(e.candidates[static_cast<std::size_t>(k)]));
    if (e.arc) json["arc_length_deg"] = RadToDeg(e.arc_length_rad);
  }
  return json;
}

void PrintRecovery(const Recovery& r) {
  const estimation::SunEstimate& e = r.estimate;
  if (e.ok()) {
    const Eigen::Vector3d& s = e.sun_S;
    fmt::print("status ok ({} estimator), {} lit face{}\n", r.estimator, e.lit,
               e.lit == 1 ? "" : "s");
    fmt::print("sun_S = ({}, {}, {})\nalpha = {} deg, phi = {} deg\n", s.x(), s.y(), s.z(),
               RadToDeg(e.alpha()), RadToDeg(e.phi()));
    fmt::print("the sensor model there misses the currents by {:.3g} I_max\n", r.residual);
  } else if (!r.bad_input) {
    fmt::print("status {}: {}\n", estimation::StatusName(e.status), r.reason);
  }
}

void Run(const RecoverOptions& options) {
  const io::Config config = Load(options.config);
  const Recovery r = Recover(config, ParseCurrents(options.currents));
  if (options.json) {
    fmt::print("{}\n", io::WriteJson(RecoveryJson(r)));
  } else {
    PrintRecovery(r);
  }
  if (r.bad_input) {
    throw UsageError(
        fmt::format("--currents: {} ({})", r.reason, estimation::StatusName(r.estimate.status)));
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

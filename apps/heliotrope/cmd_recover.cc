// `heliotrope recover`: the Sun direction from four currents (docs/specification.md §3).

#include <fmt/format.h>

#include "apps/heliotrope/common.h"
#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/format.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::cli {
namespace {

struct RecoverOptions {
  ConfigOptions config;
  std::string currents;
  bool json = false;
};

void Run(const RecoverOptions& options) {
  const io::Config config = Load(options.config);
  const sensor::PyramidSensor sensor(config.sensor);
  const auto values = io::ParseNumberList(options.currents, 4);
  if (!values) {
    throw UsageError(
        fmt::format("--currents '{}' is not four numbers i1,i2,i3,i4", options.currents));
  }
  const sensor::Currents currents{(*values)[0], (*values)[1], (*values)[2], (*values)[3]};
  // Readings come from a real sensor: judge them by the tolerance its specified errors need
  // (the campaign's), not the ideal sensor's.
  const double tolerance = campaign::DispersedConsistencyTolerance(
      config.scenario.consistency_tolerance, config.dispersion);
  const auto estimator = estimation::MakeEstimator(config.estimator_name, sensor, tolerance);
  const estimation::SunEstimate estimate = estimator->Estimate(currents);
  const std::string reason =
      estimation::DescribeStatus(estimate, currents, sensor.params().i_max, tolerance);
  const bool inconsistent = estimate.status == estimation::EstimateStatus::kInconsistent;
  // How well the answer fits (the estimators that fit the model know; for the others it is
  // computed here): the best fit's miss when inconsistent, nothing for the other statuses.
  const double residual = estimate.ok()
                              ? estimation::ModelResidual(sensor, currents, estimate.sun_S)
                              : estimate.residual;
  const bool bad_input =
      !estimate.ok() && estimate.status != estimation::EstimateStatus::kNoSun && !inconsistent;

  if (options.json) {
    if (estimate.ok()) {
      const Eigen::Vector3d& s = estimate.sun_S;
      // Estimators that know the other fits add them (the paper's does not).
      std::string extra;
      if (estimate.n_candidates > 0) {
        std::string list;
        for (int k = 0; k < estimate.n_candidates; ++k) {
          const Eigen::Vector3d& c = estimate.candidates[static_cast<std::size_t>(k)];
          list += fmt::format("{}[{},{},{}]", k == 0 ? "" : ",", io::JsonNumber(c.x()),
                              io::JsonNumber(c.y()), io::JsonNumber(c.z()));
        }
        extra = fmt::format(",\"unique\":{},\"spread_deg\":{},\"candidates\":[{}]",
                            estimate.unique ? "true" : "false",
                            io::JsonNumber(RadToDeg(estimate.spread_rad)), list);
        if (estimate.arc)
          extra += fmt::format(",\"arc_length_deg\":{}",
                               io::JsonNumber(RadToDeg(estimate.arc_length_rad)));
      }
      fmt::print(
          "{{\"sun_s\":[{},{},{}],\"alpha_deg\":{},\"phi_deg\":{},\"lit\":{},\"status\":\"ok\","
          "\"residual\":{}{}}}\n",
          io::JsonNumber(s.x()), io::JsonNumber(s.y()), io::JsonNumber(s.z()),
          io::JsonNumber(RadToDeg(estimate.alpha())), io::JsonNumber(RadToDeg(estimate.phi())),
          estimate.lit, io::JsonNumber(residual), extra);
    } else {
      fmt::print(
          "{{\"sun_s\":null,\"alpha_deg\":null,\"phi_deg\":null,\"lit\":{},\"status\":{},"
          "\"residual\":{},\"reason\":{}}}\n",
          estimate.lit, io::JsonString(estimation::StatusName(estimate.status)),
          inconsistent ? io::JsonNumber(residual) : std::string("null"), io::JsonString(reason));
    }
  } else if (estimate.ok()) {
    const Eigen::Vector3d& s = estimate.sun_S;
    fmt::print("status ok ({} estimator), {} lit face{}\n", estimator->name(), estimate.lit,
               estimate.lit == 1 ? "" : "s");
    fmt::print("sun_S = ({}, {}, {})\nalpha = {} deg, phi = {} deg\n", s.x(), s.y(), s.z(),
               RadToDeg(estimate.alpha()), RadToDeg(estimate.phi()));
    fmt::print("the sensor model there misses the currents by {:.3g} I_max\n", residual);
  } else if (!bad_input) {
    fmt::print("status {}: {}\n", estimation::StatusName(estimate.status), reason);
  }
  if (bad_input) {
    throw UsageError(
        fmt::format("--currents: {} ({})", reason, estimation::StatusName(estimate.status)));
  }
}

}  // namespace

void AddRecoverCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "recover", "The Sun direction in the sensor frame from four currents (docs/specification.md section 3)");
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

#include "heliotrope/io/campaign_json.h"

#include <fmt/format.h>

namespace heliotrope::io {
namespace {

Json DistributionJson(const stats::Distribution& d) {
  return {{"count", d.count}, {"mean", d.mean}, {"median", d.median},
          {"p95", d.p95},     {"p99", d.p99},   {"max", d.max}};
}

Json GroupJson(const campaign::Group& g) {
  return {{"trials", g.success.trials},
          {"successes", g.success.successes},
          {"success_rate", g.success.rate},
          {"wilson95", {g.success.low, g.success.high}},
          {"acquisition_time_s", DistributionJson(g.acquisition_time_s)},
          {"fuel_kg", DistributionJson(g.fuel_kg)},
          {"detected", g.detected},
          {"isolated", g.isolated},
          {"detection_delay_s", DistributionJson(g.detection_delay_s)}};
}

Json WorstJson(const campaign::CampaignSummary& s, const CampaignRun& run) {
  Json worst = Json::array();
  for (const auto& c : s.worst) {
    worst.push_back({{"case", c.case_index},
                     {"success", c.success},
                     {"acquisition_time_s", ValueOrNull(c.acquisition_time_s)},
                     {"fuel_kg", c.fuel_kg},
                     {"final_pointing_err_deg", c.final_pointing_err_deg},
                     {"failure", c.failure.empty() ? Json(nullptr) : Json(c.failure)},
                     {"command", RerunCommand(run, c.case_index)}});
  }
  return worst;
}

Json InternalFailuresJson(const campaign::CampaignSummary& s, const CampaignRun& run) {
  Json first = Json::array();
  for (const auto& c : s.first_internal_failures) {
    first.push_back({{"case", c.case_index},
                     {"reason", c.failure},
                     {"command", RerunCommand(run, c.case_index)}});
  }
  return {{"count", s.internal_failures}, {"first", first}};
}

Json TimingJson(const CampaignRun& run) {
  const double wall_s = run.wall_s;
  return {{"threads", run.threads},
          {"cases_run", run.cases_run},
          {"wall_s", wall_s},
          {"cases_per_s", wall_s > 0 ? static_cast<double>(run.cases_run) / wall_s : 0.0},
          {"sim_s_per_wall_s", wall_s > 0 ? run.simulated_s / wall_s : 0.0}};
}

// The groups by fault class, in the summary's order.
Json ByFaultJson(const campaign::CampaignSummary& s) {
  Json out = Json::object();
  for (const auto& [name, group] : s.by_fault) out[name] = GroupJson(group);
  return out;
}

}  // namespace

std::string RerunArguments(const std::optional<std::string>& config_path,
                           const std::vector<std::string>& sets,
                           const std::optional<std::string>& estimator) {
  std::string suffix;
  if (config_path) suffix += fmt::format(" --config {}", *config_path);
  for (const std::string& set : sets) suffix += fmt::format(" --set '{}'", set);
  if (estimator) suffix += fmt::format(" --estimator {}", *estimator);
  return suffix;
}

std::string RerunCommand(const CampaignRun& run, long case_index) {
  return fmt::format("heliotrope simulate --case {} --seed {}{}", case_index, run.seed,
                     run.rerun_args);
}

Json CampaignSummaryJson(const campaign::CampaignSummary& s, const CampaignRun& run) {
  return {{"cases", run.cases},
          {"seed", run.seed},
          {"all", GroupJson(s.all)},
          {"sun_in_view_at_start", GroupJson(s.sun_in_view)},
          {"sun_not_in_view_at_start", GroupJson(s.sun_not_in_view)},
          {"eclipse_at_start", GroupJson(s.eclipse_at_start)},
          {"sunlit_at_start", GroupJson(s.sunlit_at_start)},
          {"by_fault", ByFaultJson(s)},
          {"worst", WorstJson(s, run)},
          {"internal_failures", InternalFailuresJson(s, run)},
          {"inconsistent_readings",
           {{"total", s.inconsistent_readings}, {"cases", s.cases_with_inconsistent_readings}}},
          {"timing", TimingJson(run)}};
}

}  // namespace heliotrope::io

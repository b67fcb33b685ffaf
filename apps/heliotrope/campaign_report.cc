#include "apps/heliotrope/campaign_report.h"

#include <fmt/format.h>

#include "heliotrope/io/json.h"

namespace heliotrope::cli {
namespace {

io::Json DistributionJson(const stats::Distribution& d) {
  return {{"count", d.count}, {"mean", d.mean}, {"median", d.median},
          {"p95", d.p95},     {"p99", d.p99},   {"max", d.max}};
}

io::Json GroupJson(const campaign::Group& g) {
  return {{"trials", g.success.trials},
          {"successes", g.success.successes},
          {"success_rate", g.success.rate},
          {"wilson95", {g.success.low, g.success.high}},
          {"acquisition_time_s", DistributionJson(g.acquisition_time_s)},
          {"fuel_kg", DistributionJson(g.fuel_kg)}};
}

io::Json WorstJson(const campaign::CampaignSummary& s, const CampaignRun& run) {
  io::Json worst = io::Json::array();
  for (const auto& c : s.worst) {
    worst.push_back({{"case", c.case_index},
                     {"success", c.success},
                     {"acquisition_time_s", io::ValueOrNull(c.acquisition_time_s)},
                     {"fuel_kg", c.fuel_kg},
                     {"final_pointing_err_deg", c.final_pointing_err_deg},
                     {"failure", c.failure.empty() ? io::Json(nullptr) : io::Json(c.failure)},
                     {"command", RerunCommand(run, c.case_index)}});
  }
  return worst;
}

io::Json InternalFailuresJson(const campaign::CampaignSummary& s, const CampaignRun& run) {
  io::Json first = io::Json::array();
  for (const auto& c : s.first_internal_failures) {
    first.push_back({{"case", c.case_index},
                     {"reason", c.failure},
                     {"command", RerunCommand(run, c.case_index)}});
  }
  return {{"count", s.internal_failures}, {"first", first}};
}

io::Json TimingJson(const CampaignRun& run) {
  const double wall_s = run.wall_s;
  return {{"threads", run.threads},
          {"cases_run", run.cases_run},
          {"wall_s", wall_s},
          {"cases_per_s", wall_s > 0 ? static_cast<double>(run.cases_run) / wall_s : 0.0},
          {"sim_s_per_wall_s", wall_s > 0 ? run.simulated_s / wall_s : 0.0}};
}

std::string Row(const char* name, const campaign::Group& g) {
  const auto& t = g.acquisition_time_s;
  const auto& f = g.fuel_kg;
  return fmt::format(
      "{:<22} {:>6} {:>8.3f}% | {:>7.1f} {:>7.1f} {:>7.1f} {:>7.1f} {:>7.1f} | {:>7.4f} {:>7.4f} "
      "{:>7.4f} "
      "{:>7.4f} {:>7.4f}\n",
      name, g.success.trials, 100.0 * g.success.rate, t.mean, t.median, t.p95, t.p99, t.max, f.mean,
      f.median, f.p95, f.p99, f.max);
}

}  // namespace

std::string RerunCommand(const CampaignRun& run, long case_index) {
  return fmt::format("heliotrope simulate --case {} --seed {}{}", case_index, run.seed,
                     run.rerun_args);
}

std::string SummaryJson(const campaign::CampaignSummary& s, const CampaignRun& run) {
  const io::Json json = {
      {"cases", run.cases},
      {"seed", run.seed},
      {"all", GroupJson(s.all)},
      {"sun_in_view_at_start", GroupJson(s.sun_in_view)},
      {"sun_not_in_view_at_start", GroupJson(s.sun_not_in_view)},
      {"worst", WorstJson(s, run)},
      {"internal_failures", InternalFailuresJson(s, run)},
      {"inconsistent_readings",
       {{"total", s.inconsistent_readings}, {"cases", s.cases_with_inconsistent_readings}}},
      {"timing", TimingJson(run)}};
  return io::WriteJson(json) + "\n";
}

std::string SummaryTable(const campaign::CampaignSummary& s, const CampaignRun& run) {
  std::string out = fmt::format(
      "campaign: {} cases, seed {}; this run: {} cases on {} thread{} in {:.2f} s wall ({:.0f} "
      "cases/s, {:.3g} "
      "simulated s per wall s)\n",
      run.cases, run.seed, run.cases_run, run.threads, run.threads == 1 ? "" : "s", run.wall_s,
      run.wall_s > 0 ? static_cast<double>(run.cases_run) / run.wall_s : 0.0,
      run.wall_s > 0 ? run.simulated_s / run.wall_s : 0.0);
  out += fmt::format("success: {}/{} = {:.3f}% (Wilson 95% interval {:.3f}%..{:.3f}%)\n",
                     s.all.success.successes, s.all.success.trials, 100.0 * s.all.success.rate,
                     100.0 * s.all.success.low, 100.0 * s.all.success.high);
  out += fmt::format("{:<22} {:>6} {:>9} | {:^39} | {:^39}\n", "", "cases", "success",
                     "acquisition time [s]", "fuel [kg]");
  out += fmt::format(
      "{:<22} {:>6} {:>9} | {:>7} {:>7} {:>7} {:>7} {:>7} | {:>7} {:>7} {:>7} {:>7} {:>7}\n", "",
      "", "", "mean", "median", "p95", "p99", "max", "mean", "median", "p95", "p99", "max");
  out += Row("all", s.all);
  out += Row("Sun in view at start", s.sun_in_view);
  out += Row("Sun not in view", s.sun_not_in_view);
  if (s.internal_failures > 0) {
    out +=
        fmt::format("internal failures (an error or a non-finite state; recorded as failed): {}\n",
                    s.internal_failures);
    for (const auto& c : s.first_internal_failures) {
      out += fmt::format("  case {}: {}: {}\n", c.case_index, c.failure,
                         RerunCommand(run, c.case_index));
    }
  }
  if (s.inconsistent_readings > 0) {
    out += fmt::format(
        "inconsistent readings (no Sun direction fits them; not steered by): {} control cycle{} in "
        "{} case{}\n",
        s.inconsistent_readings, s.inconsistent_readings == 1 ? "" : "s",
        s.cases_with_inconsistent_readings, s.cases_with_inconsistent_readings == 1 ? "" : "s");
  }
  out += "worst cases:\n";
  for (const auto& c : s.worst) {
    out += fmt::format(
        "  case {}: {}, {}, fuel {:.4f} kg, final pointing error {:.3f} deg: {}\n", c.case_index,
        c.success           ? std::string("success")
        : c.failure.empty() ? std::string("FAILURE")
                            : "FAILURE (" + c.failure + ")",
        c.acquisition_time_s ? fmt::format("acquisition {:.1f} s", *c.acquisition_time_s)
                             : std::string("no acquisition"),
        c.fuel_kg, c.final_pointing_err_deg, RerunCommand(run, c.case_index));
  }
  return out;
}

}  // namespace heliotrope::cli

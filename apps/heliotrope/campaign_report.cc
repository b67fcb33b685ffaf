#include "apps/heliotrope/campaign_report.h"

#include <fmt/format.h>

#include "heliotrope/io/format.h"

namespace heliotrope::cli {
namespace {

std::string DistributionJson(const stats::Distribution& d) {
  return fmt::format(R"({{"count":{},"mean":{},"median":{},"p95":{},"p99":{},"max":{}}})", d.count,
                     io::JsonNumber(d.mean), io::JsonNumber(d.median), io::JsonNumber(d.p95),
                     io::JsonNumber(d.p99), io::JsonNumber(d.max));
}

std::string GroupJson(const campaign::Group& g) {
  return fmt::format(
      R"({{"trials":{},"successes":{},"success_rate":{},"wilson95":[{},{}],"acquisition_time_s":{},"fuel_kg":{}}})",
      g.success.trials, g.success.successes, io::JsonNumber(g.success.rate),
      io::JsonNumber(g.success.low), io::JsonNumber(g.success.high),
      DistributionJson(g.acquisition_time_s), DistributionJson(g.fuel_kg));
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
  std::string worst;
  for (const auto& c : s.worst) {
    worst += fmt::format(
        R"({}{{"case":{},"success":{},"acquisition_time_s":{},"fuel_kg":{},"final_pointing_err_deg":{},"failure":{},"command":{}}})",
        worst.empty() ? "" : ",", c.case_index, c.success ? "true" : "false",
        c.acquisition_time_s ? io::JsonNumber(*c.acquisition_time_s) : "null",
        io::JsonNumber(c.fuel_kg), io::JsonNumber(c.final_pointing_err_deg),
        c.failure.empty() ? "null" : io::JsonString(c.failure),
        io::JsonString(RerunCommand(run, c.case_index)));
  }
  std::string internal;
  for (const auto& c : s.first_internal_failures) {
    internal += fmt::format(R"({}{{"case":{},"reason":{},"command":{}}})",
                            internal.empty() ? "" : ",", c.case_index, io::JsonString(c.failure),
                            io::JsonString(RerunCommand(run, c.case_index)));
  }
  return fmt::format(
      R"({{"cases":{},"seed":{},"all":{},"sun_in_view_at_start":{},"sun_not_in_view_at_start":{},"worst":[{}],)"
      R"("internal_failures":{{"count":{},"first":[{}]}},)"
      R"("inconsistent_readings":{{"total":{},"cases":{}}},)"
      R"("timing":{{"threads":{},"cases_run":{},"wall_s":{},"cases_per_s":{},"sim_s_per_wall_s":{}}}}})"
      "\n",
      run.cases, run.seed, GroupJson(s.all), GroupJson(s.sun_in_view), GroupJson(s.sun_not_in_view),
      worst, s.internal_failures, internal, s.inconsistent_readings,
      s.cases_with_inconsistent_readings, run.threads, run.cases_run, io::JsonNumber(run.wall_s),
      io::JsonNumber(run.wall_s > 0 ? static_cast<double>(run.cases_run) / run.wall_s : 0.0),
      io::JsonNumber(run.wall_s > 0 ? run.simulated_s / run.wall_s : 0.0));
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

#include "heliotrope/campaign/summary.h"

#include <algorithm>
#include <set>

#include "heliotrope/fault/fault.h"
#include "heliotrope/fault/fdir.h"

namespace heliotrope::campaign {
namespace {

constexpr long kListedInternalFailures = 20;

// The group of the records that `keep` accepts.
template <typename Keep>
Group Collect(const std::vector<CaseRecord>& records, const Keep& keep) {
  long successes = 0, trials = 0, detected = 0, isolated = 0;
  std::vector<double> times, fuel, delays;
  for (const CaseRecord& c : records) {
    if (!keep(c)) continue;
    ++trials;
    fuel.push_back(c.fuel_kg);
    if (c.success) {
      ++successes;
      times.push_back(*c.acquisition_time_s);
    }
    const auto events = fault::ParseDetectionLabels(c.detected);
    const auto faults = fault::ParseLabels(c.fault);
    if (!events || !faults) continue;
    if (faults->empty()) {
      detected += !events->empty();
      continue;
    }
    const fault::FaultDetection d = fault::MatchDetections(*faults, *events).front();
    if (!d.detected) continue;
    ++detected;
    isolated += d.isolated;
    delays.push_back(d.detected_s - d.fault.start_s);
  }
  return {stats::WilsonInterval(successes, trials), stats::Describe(times), stats::Describe(fuel),
          detected, isolated, stats::Describe(delays)};
}

}  // namespace

std::string FaultClassOf(const CaseRecord& record) {
  const auto faults = fault::ParseLabels(record.fault);
  if (!faults) return record.fault;  // not a label (a record that no run made)
  if (faults->empty()) return "none";
  std::string out;
  for (const fault::Fault& f : *faults) {
    out += (out.empty() ? "" : "+") + fault::ClassName({f.component, f.kind});
  }
  return out;
}

CampaignSummary Summarize(std::vector<CaseRecord> records, std::size_t worst_count) {
  std::sort(records.begin(), records.end(),
            [](const CaseRecord& a, const CaseRecord& b) { return a.case_index < b.case_index; });
  CampaignSummary s;
  s.all = Collect(records, [](const CaseRecord&) { return true; });
  s.sun_in_view = Collect(records, [](const CaseRecord& c) { return c.sun_in_view_at_start; });
  s.sun_not_in_view = Collect(records, [](const CaseRecord& c) { return !c.sun_in_view_at_start; });
  s.eclipse_at_start = Collect(records, [](const CaseRecord& c) { return c.eclipse_at_start; });
  s.sunlit_at_start = Collect(records, [](const CaseRecord& c) { return !c.eclipse_at_start; });
  std::set<std::string> classes;
  for (const CaseRecord& c : records) classes.insert(FaultClassOf(c));
  classes.erase("none");
  s.by_fault.emplace_back("none",
                          Collect(records, [](const CaseRecord& c) { return FaultClassOf(c) == "none"; }));
  for (const std::string& name : classes) {
    s.by_fault.emplace_back(
        name, Collect(records, [&](const CaseRecord& c) { return FaultClassOf(c) == name; }));
  }
  std::vector<CaseRecord> order = records;
  std::stable_sort(order.begin(), order.end(), [](const CaseRecord& a, const CaseRecord& b) {
    if (a.success != b.success) return !a.success;
    if (a.failure.empty() != b.failure.empty()) return !a.failure.empty();
    if (!a.success) return a.final_pointing_err_deg > b.final_pointing_err_deg;
    return *a.acquisition_time_s > *b.acquisition_time_s;
  });
  order.resize(std::min(worst_count, order.size()));
  s.worst = order;
  for (const CaseRecord& c : records) {
    s.inconsistent_readings += c.inconsistent_readings;
    s.cases_with_inconsistent_readings += c.inconsistent_readings > 0;
    if (c.failure.empty()) continue;
    if (++s.internal_failures <= kListedInternalFailures) s.first_internal_failures.push_back(c);
  }
  return s;
}

}  // namespace heliotrope::campaign

#pragma once
/// The campaign's summary (docs/specification.md §6): success rate with its Wilson interval,
/// acquisition time and fuel distributions (all cases, split by whether the Sun was in view at
/// the start, and by whether the case started in an eclipse), and the worst cases.

#include <string>
#include <utility>
#include <vector>

#include "heliotrope/campaign/runner.h"
#include "heliotrope/stats/statistics.h"

namespace heliotrope::campaign {

struct Group {
  stats::Proportion success;
  stats::Distribution acquisition_time_s;  ///< over the successful cases
  stats::Distribution fuel_kg;             ///< over all cases
  /// The FDIR (CaseRecord::detected): cases with a fault whose first fault it detected (at or
  /// after the fault's start), and cases without one in which it detected anything (a false
  /// alarm); of the first, those it isolated; the detection's delay after the fault's start.
  long detected = 0;
  long isolated = 0;
  stats::Distribution detection_delay_s;
};

struct CampaignSummary {
  Group all, sun_in_view, sun_not_in_view;
  Group eclipse_at_start, sunlit_at_start;  ///< split by CaseRecord::eclipse_at_start
  /// Split by the class of the case's faults (FaultClassOf): "none" first (always there),
  /// then the classes in name order
  std::vector<std::pair<std::string, Group>> by_fault;
  std::vector<CaseRecord> worst;   ///< internal failures first, then the other failures
                                   ///< (largest final pointing error), then the slowest
                                   ///< acquisitions; at most five
  long internal_failures = 0;      ///< cases that threw or went non-finite (CaseRecord::failure)
  long inconsistent_readings = 0;  ///< control cycles with an inconsistent reading, all cases
  long cases_with_inconsistent_readings = 0;        ///< cases with at least one
  std::vector<CaseRecord> first_internal_failures;  ///< the first (by case) of them; at most 20
};

/// "none", the class of the case's one fault ("cell:stuck"), or its faults' classes joined by
/// '+' in order ("cell:dead+gyro:stuck").
std::string FaultClassOf(const CaseRecord& record);

/// Order-independent: the records are sorted by case first.
CampaignSummary Summarize(std::vector<CaseRecord> records, std::size_t worst_count = 5);

}  // namespace heliotrope::campaign

#pragma once
/// The campaign's summary (SPEC §6): success rate with its Wilson interval, acquisition time
/// and fuel distributions (all cases, and split by whether the Sun was in view at the
/// start), and the worst cases.

#include <vector>

#include "heliotrope/campaign/runner.h"
#include "heliotrope/campaign/statistics.h"

namespace heliotrope::campaign {

struct Group {
  Proportion success;
  Distribution acquisition_time_s;  ///< over the successful cases
  Distribution fuel_kg;             ///< over all cases
};

struct CampaignSummary {
  Group all, sun_in_view, sun_not_in_view;
  std::vector<CaseRecord> worst;  ///< failures first (largest final pointing error), then the
                                  ///< slowest acquisitions; at most five
};

/// Order-independent: the records are sorted by case first.
CampaignSummary Summarize(std::vector<CaseRecord> records, std::size_t worst_count = 5);

}  // namespace heliotrope::campaign

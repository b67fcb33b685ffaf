#pragma once
/// The summary of one simulated run as `heliotrope simulate --json` prints it and the Python
/// module's simulate returns it (docs/python.md lists its keys and their units).

#include "heliotrope/io/json.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::io {

/// The run `result` of `scenario`: the outcome, fuel, errors [deg], times [s], the reflected
/// light's largest current, one object per injected fault (what the fault management made
/// of it) and one per fault-management decision.
Json RunSummaryJson(const sim::Scenario& scenario, const sim::RunResult& result);

}  // namespace heliotrope::io

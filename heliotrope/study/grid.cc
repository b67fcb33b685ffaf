#include "heliotrope/study/grid.h"

#include <fmt/format.h>

#include "heliotrope/core/parameter_error.h"

namespace heliotrope::study {

void CheckGridValue(const char* field, double value, bool ok, const char* allowed) {
  if (!std::isfinite(value) || !ok) throw ParameterError(field, fmt::format("{}", value), allowed);
}

void CheckThreads(int threads) {
  if (threads < 1) throw ParameterError("threads", fmt::format("{}", threads), "an integer >= 1");
}

}  // namespace heliotrope::study

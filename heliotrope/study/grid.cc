#include "heliotrope/study/grid.h"

#include <fmt/format.h>

#include "heliotrope/core/parameter_error.h"

namespace heliotrope::study {

void CheckGridValue(const char* field, double value, bool ok, const char* allowed) {
  if (!std::isfinite(value) || !ok) throw ParameterError(field, fmt::format("{}", value), allowed);
}

void CheckGridSteps(double alpha_step_deg, double phi_step_deg) {
  CheckGridValue("alpha_step_deg", alpha_step_deg, alpha_step_deg >= kMinStepDeg,
                 "a finite step in degrees with alpha_step >= 0.0001");
  CheckGridValue("phi_step_deg", phi_step_deg, phi_step_deg >= kMinStepDeg && phi_step_deg <= 360.0,
                 "a finite step in degrees with 0.0001 <= phi_step <= 360");
}

void CheckThreads(int threads) {
  if (threads < 1) throw ParameterError("threads", fmt::format("{}", threads), "an integer >= 1");
}

}  // namespace heliotrope::study

#include "apps/heliotrope/summaries.h"

#include <fmt/format.h>

#include "heliotrope/math/angles.h"

namespace heliotrope::cli {

std::string CharacteristicSummaryText(const sensor::PyramidSensor& sensor,
                                      const study::CharacteristicSummary& s) {
  const auto& p = sensor.params();
  std::string out;
  out += fmt::format(
      "K*cos(eps1): zero below alpha = {:.2f} deg, jumps to {:.4f} there "
      "(theory: alpha_2 = beta - eps_PR = {:.4f} deg, jump to cos eps_PR = {:.4f})\n",
      s.first_lit_alpha_deg, s.jump_value, RadToDeg(p.beta - p.eps_pr), std::cos(p.eps_pr));
  out += fmt::format(
      "K*cos(eps1): largest {:.6f} at alpha = {:.2f} deg (theory: 1 at alpha = beta = {:.4f} deg "
      "when beta <= alpha_M = {:.1f} deg)\n",
      s.peak_value, s.peak_alpha_deg, RadToDeg(p.beta), RadToDeg(p.alpha_m));
  out += fmt::format(
      "i1 - i2: largest {:.6f} at alpha = {:.2f} deg; odd in alpha to {:.1e} (max |f(a) + "
      "f(-a)|)\n",
      s.max_difference, s.max_difference_alpha_deg, s.max_odd_residual);
  return out;
}

std::string ErrorMapSummaryText(const sensor::PyramidSensor& sensor,
                                const study::ErrorMapSummary& s) {
  const auto& p = sensor.params();
  std::string out;
  const double alpha_gr_deg = RadToDeg(sensor::AlphaGr(p.beta));
  if (s.largest_exact_alpha_deg) {
    out += fmt::format(
        "exact (angle error <= 1e-6 deg) for every alpha up to {} deg "
        "(theory: alpha_gr = arccot(sqrt 2 cot beta) = {:.4f} deg)\n",
        *s.largest_exact_alpha_deg, alpha_gr_deg);
  } else {
    out += fmt::format(
        "not exact even at the first alpha of the grid (theory: alpha_gr = {:.4f} deg)\n",
        alpha_gr_deg);
  }
  const auto peak = [&](const char* what, const study::ErrorPeak& e) {
    out += fmt::format(
        "peak {} error {:.3f} deg at alpha = {} deg, phi = {} deg "
        "(alpha_M = {:.1f} deg)\n",
        what, RadToDeg(e.value), e.alpha_deg, e.phi_deg, RadToDeg(p.alpha_m));
  };
  peak("alpha", s.alpha_err);
  peak("phi  ", s.phi_err);
  peak("angle", s.angle_err);
  return out;
}

}  // namespace heliotrope::cli

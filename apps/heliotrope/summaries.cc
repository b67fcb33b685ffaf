#include "apps/heliotrope/summaries.h"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "heliotrope/control/controller.h"
#include "heliotrope/fault/fault.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/paper_figures.h"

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
      "when beta <= alpha_M = {:.6g} deg)\n",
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
        "(alpha_M = {:.6g} deg)\n",
        what, RadToDeg(e.value), e.alpha_deg, e.phi_deg, RadToDeg(p.alpha_m));
  };
  peak("alpha", s.alpha_err);
  peak("phi  ", s.phi_err);
  peak("angle", s.angle_err);
  return out;
}

namespace {

std::string ReadingRow(const study::ReadingResult& r) {
  const auto deg = [](double rad) { return fmt::format("{:.1f}", RadToDeg(rad)); };
  const std::string exact = r.exact_up_to_deg ? fmt::format("{:.1f}", *r.exact_up_to_deg) : "none";
  const std::string above =
      r.rows_above_band == 0 ? "-" : deg(r.above_alpha_err_rad) + " / " + deg(r.above_phi_err_rad);
  const std::string band = r.band.rows_in_band == 0
                               ? "-"
                               : deg(r.band.alpha_err.value) + " / " + deg(r.band.phi_err.value);
  return fmt::format(
      "{:<46} | {:>11} | {:>13} | {:>15} | {:>17} | {}\n", r.name, exact, band, above,
      fmt::format("{:.1f} / {:.1f}", r.map_alpha_err.alpha_deg, r.map_phi_err.alpha_deg),
      r.peaks_in_band ? "yes" : "no");
}

}  // namespace

std::string ReadingsText(const std::vector<study::ReadingResult>& readings, double alpha_m_deg) {
  std::string out = fmt::format(
      "Readings of the paper's recovery, error maps swept outward in alpha at each azimuth; "
      "band = alpha_M ... alpha_M + {:g} deg = {:.2f} ... {:.2f} deg (degrees throughout)\n",
      study::kPaperBandWidthDeg, alpha_m_deg, alpha_m_deg + study::kPaperBandWidthDeg);
  out += fmt::format("{:<46} | {:>11} | {:>13} | {:>15} | {:>17} | {}\n", "reading", "exact up to",
                     "band alpha/phi", "above alpha/phi", "peaks at alpha/phi", "peaks in band?");
  for (const study::ReadingResult& r : readings) out += ReadingRow(r);
  out += fmt::format(
      "{:<46} | {:>11} | {:>13} | {:>15} | {:>17} | {}\n", "the paper (Figs. 6-7)",
      fmt::format("{:g}", study::kPaperAlphaGrDeg),
      fmt::format("{:g} / {:g}", study::kPaperBandAlphaErrDeg, study::kPaperBandPhiErrDeg), "lower",
      "in the band", "yes");
  return out;
}

void PrintRun(const io::Config& config, const sim::RunResult& result, double wall_s) {
  fmt::print("{} after {} s simulated ({:.3f} s wall, {:.3g} simulated s per wall s)\n",
             result.success ? "SUCCESS" : "FAILURE", result.sim_time_s, wall_s,
             result.sim_time_s / wall_s);
  if (!result.failure.empty()) fmt::print("internal failure: {}\n", result.failure);
  if (result.acquisition_time_s)
    fmt::print("acquisition (start of the success window): {} s\n", *result.acquisition_time_s);
  fmt::print(
      "fuel {:.6f} kg in {} thruster pulses; final pointing error {:.4f} deg, largest rate {:.5f} "
      "deg/s\n",
      result.fuel_kg, result.pulses, RadToDeg(result.final_pointing_err_rad),
      RadToDeg(result.final_rate_rad_s));
  fmt::print(
      "largest recovery errors: alpha {:.3f} deg, phi {:.3f} deg (phi counted where alpha >= {} "
      "deg)\n",
      RadToDeg(result.max_alpha_err_rad), RadToDeg(result.max_phi_err_rad),
      RadToDeg(config.scenario.phi_err_min_alpha_rad));
  if (result.inconsistent_readings > 0) {
    fmt::print(
        "{} control cycle{} with an inconsistent reading (no Sun direction fits it; not "
        "steered by)\n",
        result.inconsistent_readings, result.inconsistent_readings == 1 ? "" : "s");
  }
  if (result.max_albedo_current > 0.0) {
    fmt::print(
        "largest current of light reflected by the Moon or the Earth: {:.4g} I_max on a "
        "cell (trace.csv, albedo_1..4)\n",
        result.max_albedo_current);
  }
  for (const fault::FdirEvent& e : result.fdir_events) {
    fmt::print("fault management: {}{} suspected at {} s{}\n", fault::ComponentName(e.component),
               e.index > 0 ? fmt::format(" {}", e.index) : std::string(), e.detected_s,
               e.isolated ? ", isolated" : ", not isolated");
  }
  constexpr std::size_t kShown = 12;
  fmt::print("{} mode change{}:", result.modes.size(), result.modes.size() == 1 ? "" : "s");
  for (std::size_t k = 0; k < std::min(kShown, result.modes.size()); ++k) {
    fmt::print(" {} s {};", result.modes[k].t_s, control::ModeName(result.modes[k].mode));
  }
  if (result.modes.size() > kShown) fmt::print(" ... (all in trace.csv, column mode)");
  fmt::print("\n");
}

}  // namespace heliotrope::cli

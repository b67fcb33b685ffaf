#include "heliotrope/study/paper_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "heliotrope/core/parallel.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/grid.h"

namespace heliotrope::study {
namespace {

constexpr double kAlphaMToleranceDeg = 1e-4;
constexpr double kSharpnessStepDeg = 0.25;
// The coarse starts refined: the sensor's symmetry (90° turns and mirror images) makes eight
// copies of each good start, which the spacecraft's unequal inertia tells apart only slightly.
constexpr std::size_t kRefinedCells = 8;

sensor::PyramidSensorParams WithAlphaM(sensor::PyramidSensorParams p, double alpha_m_deg) {
  p.alpha_m = DegToRad(alpha_m_deg);
  return p;
}

// The band peaks in degrees, for the ε_PR check.
struct PeaksDeg {
  double alpha, phi;
};
PeaksDeg InDegrees(const BandPeaks& peaks) {
  return {RadToDeg(peaks.alpha_err.value), RadToDeg(peaks.phi_err.value)};
}

void CheckEpsPr(const BandGrid& grid, int threads, AlphaMFit* fit,
                const sensor::PyramidSensorParams& at_fit) {
  fit->eps_min_deg = RadToDeg(sensor::MinEpsPrWithoutSingleFace(at_fit.beta));
  std::vector<double> eps_deg;
  for (double e = std::ceil(fit->eps_min_deg); e < 90.0; e += 1.0) eps_deg.push_back(e);
  eps_deg.insert(eps_deg.begin(), fit->eps_min_deg);
  eps_deg.push_back(90.0);
  fit->eps_alpha_err_min_deg = fit->eps_phi_err_min_deg = std::numeric_limits<double>::infinity();
  fit->eps_alpha_err_max_deg = fit->eps_phi_err_max_deg = 0.0;
  for (double e : eps_deg) {
    sensor::PyramidSensorParams p = at_fit;
    p.eps_pr = DegToRad(e);
    const PeaksDeg peaks = InDegrees(PaperBandPeaks(p, grid, threads));
    fit->eps_alpha_err_min_deg = std::min(fit->eps_alpha_err_min_deg, peaks.alpha);
    fit->eps_alpha_err_max_deg = std::max(fit->eps_alpha_err_max_deg, peaks.alpha);
    fit->eps_phi_err_min_deg = std::min(fit->eps_phi_err_min_deg, peaks.phi);
    fit->eps_phi_err_max_deg = std::max(fit->eps_phi_err_max_deg, peaks.phi);
  }
}

}  // namespace

BandPeaks PaperBandPeaks(const sensor::PyramidSensorParams& params, const BandGrid& grid,
                         int threads) {
  const sensor::PyramidSensor sensor(params);
  const double alpha_m_deg = RadToDeg(params.alpha_m);
  if (!(alpha_m_deg + kPaperBandWidthDeg < 90.0)) {
    throw ParameterError("alpha_m", fmt::format("{}", params.alpha_m),
                         "an angle with alpha_m + 4 deg below 90 deg, so the band is in view");
  }
  const double n_steps = std::round(kPaperBandWidthDeg / grid.alpha_step_deg);
  if (!(grid.alpha_step_deg >= kMinStepDeg) ||
      std::abs(n_steps * grid.alpha_step_deg - kPaperBandWidthDeg) > 1e-9) {
    throw ParameterError("alpha_step_deg", fmt::format("{}", grid.alpha_step_deg),
                         "a step in degrees of at least 0.0001 that divides the band's 4 deg, so "
                         "that the band's grid ends on alpha_M + 4 deg");
  }
  ErrorMapGrid map;
  map.alpha_min_deg = alpha_m_deg;
  // Half a step beyond α_M + 4° ends the grid on α_M + 4° itself (at most 90°).
  map.alpha_max_deg = std::min(90.0, alpha_m_deg + kPaperBandWidthDeg + 0.5 * grid.alpha_step_deg);
  map.alpha_step_deg = grid.alpha_step_deg;
  map.phi_step_deg = grid.phi_step_deg;
  const estimation::PaperEstimator paper(sensor);
  return PeaksInBand(ComputeErrorMap(sensor, paper, map, threads), alpha_m_deg);
}

AlphaMFit FitAlphaM(const sensor::PyramidSensorParams& base, double target_alpha_err_rad,
                    const BandGrid& grid, int threads) {
  CheckThreads(threads);
  sensor::ValidatePyramidSensorParams(base);
  AlphaMFit fit;
  fit.alpha_gr_deg = RadToDeg(sensor::AlphaGr(base.beta));
  const auto peak_at = [&](double alpha_m_deg) {
    return PaperBandPeaks(WithAlphaM(base, alpha_m_deg), grid, threads);
  };
  double lo = fit.alpha_gr_deg + 0.5, hi = 85.0;
  const double at_lo = peak_at(lo).alpha_err.value, at_hi = peak_at(hi).alpha_err.value;
  if (!std::isfinite(target_alpha_err_rad) || target_alpha_err_rad < at_lo ||
      target_alpha_err_rad > at_hi) {
    throw ParameterError(
        "target_alpha_err_rad", fmt::format("{}", target_alpha_err_rad),
        fmt::format("a band peak that some alpha_M in [{:.4f}, {}] deg gives: {:.4f} .. {:.4f} "
                    "rad",
                    lo, hi, at_lo, at_hi));
  }
  while (hi - lo > kAlphaMToleranceDeg) {
    const double mid = 0.5 * (lo + hi);
    (peak_at(mid).alpha_err.value < target_alpha_err_rad ? lo : hi) = mid;
    ++fit.iterations;
  }
  fit.alpha_m_deg = 0.5 * (lo + hi);
  fit.peaks = peak_at(fit.alpha_m_deg);
  const PeaksDeg up = InDegrees(peak_at(fit.alpha_m_deg + kSharpnessStepDeg));
  const PeaksDeg down = InDegrees(peak_at(fit.alpha_m_deg - kSharpnessStepDeg));
  fit.alpha_err_per_deg = (up.alpha - down.alpha) / (2.0 * kSharpnessStepDeg);
  fit.phi_err_per_deg = (up.phi - down.phi) / (2.0 * kSharpnessStepDeg);
  CheckEpsPr(grid, threads, &fit, WithAlphaM(base, fit.alpha_m_deg));
  return fit;
}

sim::Scenario PaperTurnScenario(const sim::Scenario& base, double alpha0_deg, double phi0_deg) {
  sim::Scenario s = base;
  s.estimator_name = "paper";
  s.q_NB = sim::AttitudeFromSunAngles(DegToRad(alpha0_deg), DegToRad(phi0_deg), s.sensor_mount.R_BS,
                                      s.sun_N);
  return s;
}

TurnFigures FlyPaperTurn(const sim::Scenario& base, double alpha0_deg, double phi0_deg) {
  const sim::RunResult r = sim::RunSimulation(PaperTurnScenario(base, alpha0_deg, phi0_deg));
  return {r.success, RadToDeg(r.max_alpha_err_rad), RadToDeg(r.max_phi_err_rad),
          r.acquisition_time_s.value_or(0.0)};
}

double TurnMisfit(const TurnFigures& figures, double target_alpha_err_deg,
                  double target_phi_err_deg) {
  if (!figures.success) return std::numeric_limits<double>::infinity();
  constexpr double kToleranceDeg = 2.0;
  return std::max(std::abs(figures.alpha_err_deg - target_alpha_err_deg),
                  std::abs(figures.phi_err_deg - target_phi_err_deg)) /
         kToleranceDeg;
}

namespace {

void ValidateTurnFitGrid(const TurnFitGrid& g) {
  CheckGridValue("alpha_max_deg", g.alpha_max_deg, g.alpha_max_deg > 0.0 && g.alpha_max_deg <= 90.0,
                 "an angle in degrees with 0 < alpha_max <= 90");
  CheckGridValue("alpha_min_deg", g.alpha_min_deg,
                 g.alpha_min_deg > 0.0 && g.alpha_min_deg < g.alpha_max_deg,
                 "an angle in degrees with 0 < alpha_min < alpha_max");
  for (const auto& [field, step] : {std::pair{"coarse_alpha_step_deg", g.coarse_alpha_step_deg},
                                    std::pair{"coarse_phi_step_deg", g.coarse_phi_step_deg},
                                    std::pair{"fine_step_deg", g.fine_step_deg}}) {
    CheckGridValue(field, step, step >= kMinStepDeg && step <= 360.0,
                   "a step in degrees with 0.0001 <= step <= 360");
  }
  // The cost is bounded, so that no accepted grid runs for hours: at most kMaxStarts coarse
  // starts, and as many in each refined cell.
  constexpr double kMaxStarts = 200000.0;
  const double span = g.alpha_max_deg - g.alpha_min_deg;
  CheckGridValue("coarse_alpha_step_deg", g.coarse_alpha_step_deg,
                 span / g.coarse_alpha_step_deg * 360.0 / g.coarse_phi_step_deg <= kMaxStarts,
                 "coarse steps giving at most 200000 starts");
  CheckGridValue(
      "fine_step_deg", g.fine_step_deg,
      4.0 * g.coarse_alpha_step_deg * g.coarse_phi_step_deg / (g.fine_step_deg * g.fine_step_deg) <=
          kMaxStarts,
      "a fine step giving at most 200000 starts within one coarse step of a coarse start");
}

struct Start {
  double alpha0_deg, phi0_deg;
};

std::vector<TurnFigures> FlyAll(const sim::Scenario& base, const std::vector<Start>& starts,
                                int threads) {
  std::vector<TurnFigures> figures(starts.size());
  ParallelFor(static_cast<long>(starts.size()), threads, [&](long k) {
    const Start& s = starts[static_cast<std::size_t>(k)];
    figures[static_cast<std::size_t>(k)] = FlyPaperTurn(base, s.alpha0_deg, s.phi0_deg);
  });
  return figures;
}

// The indices of the `n` starts of least misfit, best first; ties in the list's order, so the
// answer does not depend on the number of threads. Failed turns (infinite misfit) are left out.
std::vector<std::size_t> Best(const std::vector<TurnFigures>& figures, std::size_t n,
                              double target_alpha, double target_phi) {
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < figures.size(); ++k) {
    if (std::isfinite(TurnMisfit(figures[k], target_alpha, target_phi))) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return TurnMisfit(figures[a], target_alpha, target_phi) <
           TurnMisfit(figures[b], target_alpha, target_phi);
  });
  if (order.size() > n) order.resize(n);
  return order;
}

// α0 from `alpha_lo` in `step`s below `alpha_hi` (and within the grid's α range); φ0 from
// `phi_lo` in `step`s up to `phi_hi` exclusive, wrapped to [0°, 360°).
std::vector<Start> Starts(const TurnFitGrid& g, double alpha_lo, double alpha_hi, double alpha_step,
                          double phi_lo, double phi_hi, double phi_step) {
  std::vector<Start> starts;
  alpha_lo = std::max(alpha_lo, g.alpha_min_deg);
  alpha_hi = std::min(alpha_hi, g.alpha_max_deg);
  const long n_alpha = CountBelow(alpha_hi - alpha_lo, alpha_step);
  const long n_phi = CountBelow(phi_hi - phi_lo, phi_step);
  for (long i = 0; i < n_alpha; ++i) {
    for (long j = 0; j < n_phi; ++j) {
      const double phi = std::fmod(GridPoint(phi_lo, j, phi_step) + 360.0, 360.0);
      starts.push_back({GridPoint(alpha_lo, i, alpha_step), phi});
    }
  }
  return starts;
}

}  // namespace

TurnFit FitTestTurn(const sim::Scenario& base, double target_alpha_err_deg,
                    double target_phi_err_deg, const TurnFitGrid& grid, int threads) {
  ValidateTurnFitGrid(grid);
  CheckThreads(threads);
  sim::ValidateScenario(PaperTurnScenario(base, grid.alpha_min_deg, 0.0));
  const std::vector<Start> coarse =
      Starts(grid, grid.alpha_min_deg, grid.alpha_max_deg, grid.coarse_alpha_step_deg, 0.0, 360.0,
             grid.coarse_phi_step_deg);
  const std::vector<TurnFigures> coarse_figures = FlyAll(base, coarse, threads);
  const std::vector<std::size_t> cells =
      Best(coarse_figures, kRefinedCells, target_alpha_err_deg, target_phi_err_deg);
  if (cells.empty()) {
    throw ParameterError("grid", "every start",
                         "a grid with at least one start whose turn succeeds");
  }
  // Each refined cell: its coarse start first, then the fine grid within one coarse step.
  std::vector<Start> fine;
  const double da = grid.coarse_alpha_step_deg, dp = grid.coarse_phi_step_deg;
  for (const std::size_t c : cells) {
    const Start& s = coarse[c];
    fine.push_back(s);
    const std::vector<Start> cell =
        Starts(grid, s.alpha0_deg - da, s.alpha0_deg + da, grid.fine_step_deg, s.phi0_deg - dp,
               s.phi0_deg + dp, grid.fine_step_deg);
    fine.insert(fine.end(), cell.begin(), cell.end());
  }
  const std::vector<TurnFigures> fine_figures = FlyAll(base, fine, threads);
  const std::size_t at = Best(fine_figures, 1, target_alpha_err_deg, target_phi_err_deg).front();
  const Start best = fine[at];
  const TurnFigures figures = fine_figures[at];

  TurnFit fit;
  fit.alpha0_deg = best.alpha0_deg;
  fit.phi0_deg = best.phi0_deg;
  fit.figures = figures;
  fit.misfit = TurnMisfit(figures, target_alpha_err_deg, target_phi_err_deg);
  const double h = grid.fine_step_deg;
  const auto fly = [&](double a, double p) { return FlyPaperTurn(base, a, p); };
  // One-sided at the grid's edges: a start outside it (α0 ≥ 90°: the Sun not in view) is
  // another kind of run.
  const double a_hi =
      best.alpha0_deg + h < grid.alpha_max_deg ? best.alpha0_deg + h : best.alpha0_deg;
  const double a_lo =
      best.alpha0_deg - h >= grid.alpha_min_deg ? best.alpha0_deg - h : best.alpha0_deg;
  const TurnFigures up_a = fly(a_hi, best.phi0_deg), down_a = fly(a_lo, best.phi0_deg);
  const TurnFigures up_p = fly(best.alpha0_deg, best.phi0_deg + h);
  const TurnFigures down_p = fly(best.alpha0_deg, best.phi0_deg - h);
  const double span_a = a_hi - a_lo;
  if (span_a > 0.0) {
    fit.alpha_err_per_alpha0 = (up_a.alpha_err_deg - down_a.alpha_err_deg) / span_a;
    fit.phi_err_per_alpha0 = (up_a.phi_err_deg - down_a.phi_err_deg) / span_a;
  }  // else the grid holds one α0 only: not measured (left empty)
  fit.alpha_err_per_phi0 = (up_p.alpha_err_deg - down_p.alpha_err_deg) / (2.0 * h);
  fit.phi_err_per_phi0 = (up_p.phi_err_deg - down_p.phi_err_deg) / (2.0 * h);
  fit.runs = static_cast<long>(coarse.size() + fine.size()) + 4;
  return fit;
}

}  // namespace heliotrope::study

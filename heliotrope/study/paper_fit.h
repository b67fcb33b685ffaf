#pragma once
/// Fitting what the paper leaves unpublished to the figures it prints (docs/studies.md,
/// "Reproducing the paper"): the baffle angle α_M from its error maps' band peaks (Figs. 6-7),
/// then the start of its test turn from the turn's largest recovery errors (Figs. 9-10).
///
/// Both fits use the paper's recovery as docs/specification.md §3 fixes it (the "paper"
/// estimator). β stays arctan √6, so α_gr stays 60°; ε_PR is only checked: over the range
/// the paper allows (β − ε_PR < 0, and no single lit face up to α_gr) it does not move the
/// band peaks enough to be fitted.

#include <optional>
#include <vector>

#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/study/paper_figures.h"

namespace heliotrope::study {

/// The error map on which the band peaks are measured: α over [α_M, α_M + 4°] inclusive,
/// φ over [0°, 360°).
struct BandGrid {
  double alpha_step_deg = 0.01;  ///< [deg] ≥ kMinStepDeg
  double phi_step_deg = 0.05;    ///< [deg] kMinStepDeg ≤ step ≤ 360
};

/// The band peaks of the paper's recovery for `params` (α_M + 4° must stay below 90°).
/// Throws ParameterError on bad parameters, grid or thread count.
BandPeaks PaperBandPeaks(const sensor::PyramidSensorParams& params, const BandGrid& grid,
                         int threads);

struct AlphaMFit {
  double alpha_m_deg = 0.0;  ///< [deg] the α_M whose band peak in α is the target
  BandPeaks peaks;           ///< at that α_M
  /// [deg per deg] how far the band peaks move per degree of α_M, at the fit (central
  /// difference over ±0.25°): the fit's sharpness.
  double alpha_err_per_deg = 0.0;
  double phi_err_per_deg = 0.0;
  double alpha_gr_deg = 0.0;  ///< [deg] the sensor's α_gr (β is not fitted)
  /// The ε_PR check, at the fitted α_M: ε_PR from its smallest allowed value (eps_min_deg,
  /// MinEpsPrWithoutSingleFace, which also exceeds β) to 90° in 1° steps and at 90°.
  double eps_min_deg = 0.0;
  double eps_alpha_err_min_deg = 0.0, eps_alpha_err_max_deg = 0.0;  ///< band α peak's range
  double eps_phi_err_min_deg = 0.0, eps_phi_err_max_deg = 0.0;      ///< band φ peak's range
  int iterations = 0;  ///< bisection steps
};

/// Finds, by bisection to 1e-4°, the α_M in [α_gr + 0.5°, 85°] whose band peak in α is
/// `target_alpha_err_rad` (the band peak grows with α_M), keeping the other parameters of
/// `base`. Throws ParameterError ("target_alpha_err_rad") when no α_M there reaches it.
AlphaMFit FitAlphaM(const sensor::PyramidSensorParams& base, double target_alpha_err_rad,
                    const BandGrid& grid, int threads);

/// The figures of one test turn flown with the paper's recovery.
struct TurnFigures {
  bool success = false;
  double alpha_err_deg = 0.0;  ///< [deg] RunResult::max_alpha_err_rad
  double phi_err_deg = 0.0;    ///< [deg] RunResult::max_phi_err_rad
  double acquisition_s = 0.0;  ///< [s] 0 without success
};

/// `base` (its sensor, spacecraft, controller and initial rate) with the "paper" estimator
/// and the attitude at which the Sun is first seen at (α0, φ0) in S.
sim::Scenario PaperTurnScenario(const sim::Scenario& base, double alpha0_deg, double phi0_deg);

/// Flies PaperTurnScenario(base, α0, φ0).
TurnFigures FlyPaperTurn(const sim::Scenario& base, double alpha0_deg, double phi0_deg);

/// The starts searched: α0 over [alpha_min_deg, alpha_max_deg) and φ0 over [0°, 360°) on a
/// coarse grid, then on a fine one around each of the eight best coarse starts (± one coarse
/// step; the sensor's symmetry gives eight copies of a good start), the coarse start included.
struct TurnFitGrid {
  double alpha_min_deg = 60.0;  ///< [deg] 0 < min < max
  double alpha_max_deg = 90.0;  ///< [deg] ≤ 90: the Sun in the field of view
  double coarse_alpha_step_deg = 1.0;
  double coarse_phi_step_deg = 5.0;
  double fine_step_deg = 0.1;  ///< [deg] both angles
};

struct TurnFit {
  double alpha0_deg = 0.0, phi0_deg = 0.0;  ///< [deg] the best start
  TurnFigures figures;                      ///< its turn
  /// max(|α err − target α| / 2°, |φ err − target φ| / 2°): ≤ 1 is within the acceptance
  /// of docs/studies.md; a start whose turn fails is never chosen.
  double misfit = 0.0;
  /// [deg per deg] the turn's largest errors per degree of α0 and of φ0 at the fit (central
  /// difference over ± fine_step, one-sided at the grid's α edges): the fit's sharpness. Per
  /// α0 it is not measured (empty) when the grid holds a single α0 around the fit.
  std::optional<double> alpha_err_per_alpha0, phi_err_per_alpha0;
  double alpha_err_per_phi0 = 0.0, phi_err_per_phi0 = 0.0;
  long runs = 0;  ///< turns flown
};

/// The misfit of TurnFit for one turn (infinite when it fails).
double TurnMisfit(const TurnFigures& figures, double target_alpha_err_deg,
                  double target_phi_err_deg);

/// Searches the grid for the start whose turn's largest recovery errors are nearest the
/// targets. The result does not depend on `threads`. Throws ParameterError on a bad grid or
/// thread count, and when no start on the grid succeeds.
TurnFit FitTestTurn(const sim::Scenario& base, double target_alpha_err_deg,
                    double target_phi_err_deg, const TurnFitGrid& grid, int threads);

}  // namespace heliotrope::study

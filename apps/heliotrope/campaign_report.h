#pragma once
// The campaign summary as summary.json (io/campaign_json.h) and as the table the command prints;
// the report's table of the paper's figures beside this run's (docs/report.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "heliotrope/campaign/summary.h"
#include "heliotrope/environment/environment.h"
#include "heliotrope/io/campaign_json.h"
#include "heliotrope/io/json.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/study/error_map.h"

namespace heliotrope::cli {

// How the campaign was run (io::CampaignRun), and its rerun commands.
using io::CampaignRun;
using io::RerunCommand;

/// summary.json's text (io::CampaignSummaryJson) and its newline.
std::string SummaryJson(const campaign::CampaignSummary& summary, const CampaignRun& run);
std::string SummaryTable(const campaign::CampaignSummary& summary, const CampaignRun& run);

/// One figure the paper prints (study/paper_figures.h) beside the one this run measured.
struct PaperFigureRow {
  std::string figure;          ///< what is compared, in words
  double paper;                ///< the paper's figure, in `unit`
  std::optional<double> ours;  ///< this run's, in `unit`; none when the run has no such figure
  std::string unit;            ///< "deg", "1 = ends on the Sun", "share of cases"
  std::string paper_shown;     ///< the paper's figure as the tables show it
  std::string ours_shown;      ///< ours as the tables show it
  std::string where;           ///< where on the map ours is ("at α = 76.1°, φ = 45°"), or empty
  std::string acceptance;      ///< how close ours must be to the paper's, in words
  bool within;                 ///< ours is within that acceptance
  std::string command;         ///< the command that reproduces ours
};

/// Rows 1-3: the paper estimator's error map `rows` (its Figs. 6-7): exact recovery up to
/// α_gr, and the band peaks over [α_M, α_M + 4°] (study::PeaksInBand). `command` makes the map.
std::vector<PaperFigureRow> ErrorMapFigures(const std::vector<study::ErrorMapRow>& rows,
                                            double alpha_m_deg, const std::string& command);

/// Rows 4-6: the test turn flown with the paper's estimator (its Figs. 9-11).
std::vector<PaperFigureRow> TurnFigures(const sim::RunResult& turn, const std::string& command);

/// Row 7: the campaign's successes of `cases`, flown with `estimator`.
PaperFigureRow CampaignFigure(long successes, long cases, const std::string& estimator,
                              const std::string& command);

/// The case the report's turn through an eclipse reruns (docs/report.md): of the successful
/// cases that start in an eclipse, the one with the median acquisition time (ordered by time,
/// then by case number; of an even count the earlier of the middle two). None when no such
/// case succeeded.
std::optional<campaign::CaseRecord> MedianEclipseCase(
    const std::vector<campaign::CaseRecord>& records);

/// [deg] Where the spacecraft of `orbit` is at the run's start (orbit.epoch_offset_s after the
/// epoch of its elements), as the angle in the orbit plane from orbit midnight (the direction
/// away from the Sun, projected into the plane) to the spacecraft, positive in the direction
/// of motion, in [-180, 180]: a case that starts in the shadow has a small |angle|, the
/// shadow's exit lies ahead of it. 0 when the Sun is along the orbit's normal. `orbit` has a
/// central body (not "none"); it is validated (environment::MakeEnvironment).
double PhaseFromMidnightDeg(const environment::OrbitParams& orbit);

/// The rows as manifest.json's "paper_figures" list, and as the text table `report` prints.
io::Json PaperFiguresJson(const std::vector<PaperFigureRow>& rows);
std::string PaperFiguresTable(const std::vector<PaperFigureRow>& rows);

}  // namespace heliotrope::cli

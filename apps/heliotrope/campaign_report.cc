#include "apps/heliotrope/campaign_report.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "heliotrope/io/json.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/paper_figures.h"

namespace heliotrope::cli {
namespace {

std::string Row(std::string_view name, const campaign::Group& g) {
  const auto& t = g.acquisition_time_s;
  const auto& f = g.fuel_kg;
  return fmt::format(
      "{:<22} {:>6} {:>8.3f}% | {:>7.1f} {:>7.1f} {:>7.1f} {:>7.1f} {:>7.1f} | {:>7.4f} {:>7.4f} "
      "{:>7.4f} "
      "{:>7.4f} {:>7.4f}\n",
      name, g.success.trials, 100.0 * g.success.rate, t.mean, t.median, t.p95, t.p99, t.max, f.mean,
      f.median, f.p95, f.p99, f.max);
}

// How close ours must be to the paper's figure (docs/report.md): the paper prints α_gr as
// "≈ 60°", its peaks to the degree and the test turn's errors read off its Figs. 9-10.
constexpr double kExactUpToToleranceDeg = 0.05;
constexpr double kBandAlphaToleranceDeg = 1.0;
constexpr double kBandPhiToleranceDeg = 2.5;
constexpr double kTurnToleranceDeg = 2.0;

// A row whose figure is an angle [deg]: ours within `tolerance_deg` of the paper's.
PaperFigureRow AngleRow(std::string figure, double paper_deg, std::string paper_shown,
                        std::optional<double> ours_deg, double tolerance_deg, std::string command) {
  const bool within = ours_deg && std::abs(*ours_deg - paper_deg) <= tolerance_deg;
  return {std::move(figure),
          paper_deg,
          ours_deg,
          "deg",
          std::move(paper_shown),
          ours_deg ? fmt::format("{:.2f}°", *ours_deg) : std::string("none"),
          "",
          fmt::format("|Δ| ≤ {:g}°", tolerance_deg),
          within,
          std::move(command)};
}

// A band peak's row: its size [deg] and where it is, none when the map has no row in the band.
PaperFigureRow BandRow(std::string figure, double paper_deg, double tolerance_deg,
                       const study::ErrorPeak& peak, long rows_in_band, std::string command) {
  if (rows_in_band == 0) {
    PaperFigureRow row =
        AngleRow(std::move(figure), paper_deg, fmt::format("up to {:g}°", paper_deg), std::nullopt,
                 tolerance_deg, std::move(command));
    row.ours_shown = "none (no row of the map in the band)";
    return row;
  }
  PaperFigureRow row = AngleRow(std::move(figure), paper_deg, fmt::format("up to {:g}°", paper_deg),
                                RadToDeg(peak.value), tolerance_deg, std::move(command));
  row.where = fmt::format("at α = {:g}°, φ = {:g}°", peak.alpha_deg, peak.phi_deg);
  return row;
}

// 10000 as "10,000".
std::string Thousands(long n) {
  std::string digits = std::to_string(n);
  for (int k = static_cast<int>(digits.size()) - 3; k > (n < 0 ? 1 : 0); k -= 3)
    digits.insert(static_cast<std::size_t>(k), ",");
  return digits;
}

}  // namespace

std::vector<PaperFigureRow> ErrorMapFigures(const std::vector<study::ErrorMapRow>& rows,
                                            double alpha_m_deg, const std::string& command) {
  const study::ErrorMapSummary summary = study::SummarizeErrorMap(rows);
  PaperFigureRow exact =
      AngleRow("recovery exact up to α_gr, the paper's estimator (Figs. 6-7)",
               study::kPaperAlphaGrDeg, fmt::format("≈ {:g}°", study::kPaperAlphaGrDeg),
               summary.largest_exact_alpha_deg, kExactUpToToleranceDeg, command);
  if (!summary.largest_exact_alpha_deg) exact.ours_shown = "none (not exact at the map's first α)";
  const study::BandPeaks band = study::PeaksInBand(rows, alpha_m_deg);
  const std::string where =
      fmt::format("over α_M … α_M + {:g}° = {:g}° … {:g}°", study::kPaperBandWidthDeg, alpha_m_deg,
                  alpha_m_deg + study::kPaperBandWidthDeg);
  return {std::move(exact),
          BandRow("band peak of the α error " + where + " (Fig. 6)", study::kPaperBandAlphaErrDeg,
                  kBandAlphaToleranceDeg, band.alpha_err, band.rows_in_band, command),
          BandRow("band peak of the φ error " + where + " (Fig. 7)", study::kPaperBandPhiErrDeg,
                  kBandPhiToleranceDeg, band.phi_err, band.rows_in_band, command)};
}

std::vector<PaperFigureRow> TurnFigures(const sim::RunResult& turn, const std::string& command) {
  PaperFigureRow success{"test turn with the paper's estimator ends on the Sun (Fig. 11)",
                         1.0,
                         turn.success ? 1.0 : 0.0,
                         "1 = ends on the Sun",
                         "yes",
                         turn.success ? "yes" : "no",
                         "",
                         "succeeds",
                         turn.success,
                         command};
  return {
      AngleRow("test turn: largest α recovery error, the paper's estimator (Fig. 9)",
               study::kPaperTurnAlphaErrDeg, fmt::format("≈ {:g}°", study::kPaperTurnAlphaErrDeg),
               RadToDeg(turn.max_alpha_err_rad), kTurnToleranceDeg, command),
      AngleRow("test turn: largest φ recovery error, the paper's estimator (Fig. 10)",
               study::kPaperTurnPhiErrDeg, fmt::format("≈ {:g}°", study::kPaperTurnPhiErrDeg),
               RadToDeg(turn.max_phi_err_rad), kTurnToleranceDeg, command),
      std::move(success)};
}

PaperFigureRow CampaignFigure(long successes, long cases, const std::string& estimator,
                              const std::string& command) {
  return {fmt::format("campaign: the cases that succeed (ours: {} cases, estimator {}; the "
                      "paper's: {})",
                      Thousands(cases), estimator, Thousands(study::kPaperCampaignCases)),
          1.0,
          cases > 0 ? static_cast<double>(successes) / static_cast<double>(cases) : 0.0,
          "share of cases",
          fmt::format("{0} of {0}, \"confirmed\"", Thousands(study::kPaperCampaignCases)),
          fmt::format("{} of {}", Thousands(successes), Thousands(cases)),
          "",
          "all cases succeed",
          cases > 0 && successes == cases,
          command};
}

std::optional<campaign::CaseRecord> MedianEclipseCase(
    const std::vector<campaign::CaseRecord>& records) {
  std::vector<const campaign::CaseRecord*> eclipsed;
  for (const campaign::CaseRecord& c : records) {
    if (c.success && c.eclipse_at_start && c.acquisition_time_s) eclipsed.push_back(&c);
  }
  if (eclipsed.empty()) return std::nullopt;
  const auto earlier = [](const campaign::CaseRecord* a, const campaign::CaseRecord* b) {
    return std::pair(*a->acquisition_time_s, a->case_index) <
           std::pair(*b->acquisition_time_s, b->case_index);
  };
  const auto middle = eclipsed.begin() + static_cast<long>((eclipsed.size() - 1) / 2);
  std::nth_element(eclipsed.begin(), middle, eclipsed.end(), earlier);
  return **middle;
}

double PhaseFromMidnightDeg(const environment::OrbitParams& orbit) {
  const auto world = environment::MakeEnvironment(orbit, 1.0);  // only its start is read
  const environment::SunSample start = world->At(0.0);
  // The orbit's normal, p × q of the perifocal axes (it does not depend on the periapsis).
  const double si = std::sin(orbit.inclination_rad);
  const Eigen::Vector3d h(si * std::sin(orbit.raan_rad), -si * std::cos(orbit.raan_rad),
                          std::cos(orbit.inclination_rad));
  const Eigen::Vector3d midnight = -(start.sun_N - start.sun_N.dot(h) * h);
  const Eigen::Vector3d& r = start.r_N_km;
  return RadToDeg(std::atan2(h.dot(midnight.cross(r)), midnight.dot(r)));
}

io::Json PaperFiguresJson(const std::vector<PaperFigureRow>& rows) {
  io::Json list = io::Json::array();
  for (const PaperFigureRow& r : rows) {
    list.push_back({{"figure", r.figure},
                    {"paper", r.paper},
                    {"ours", io::ValueOrNull(r.ours)},
                    {"unit", r.unit},
                    {"paper_shown", r.paper_shown},
                    {"ours_shown", r.ours_shown},
                    {"where", r.where},
                    {"acceptance", r.acceptance},
                    {"within", r.within},
                    {"command", r.command}});
  }
  return list;
}

std::string PaperFiguresTable(const std::vector<PaperFigureRow>& rows) {
  std::string out = "the paper's figures beside this run's (docs/report.md):\n";
  int number = 0;
  for (const PaperFigureRow& r : rows) {
    out += fmt::format("{:>3}. {}\n     the paper {} | ours {}{}{} | {}: {}\n     $ {}\n", ++number,
                       r.figure, r.paper_shown, r.ours_shown, r.where.empty() ? "" : " ", r.where,
                       r.acceptance, r.within ? "yes" : "NO", r.command);
  }
  return out;
}

std::string SummaryJson(const campaign::CampaignSummary& s, const CampaignRun& run) {
  return io::WriteJson(io::CampaignSummaryJson(s, run)) + "\n";
}

std::string SummaryTable(const campaign::CampaignSummary& s, const CampaignRun& run) {
  std::string out = fmt::format(
      "campaign: {} cases, seed {}; this run: {} cases on {} thread{} in {:.2f} s wall ({:.0f} "
      "cases/s, {:.3g} "
      "simulated s per wall s)\n",
      run.cases, run.seed, run.cases_run, run.threads, run.threads == 1 ? "" : "s", run.wall_s,
      run.wall_s > 0 ? static_cast<double>(run.cases_run) / run.wall_s : 0.0,
      run.wall_s > 0 ? run.simulated_s / run.wall_s : 0.0);
  out += fmt::format("success: {}/{} = {:.3f}% (Wilson 95% interval {:.3f}%..{:.3f}%)\n",
                     s.all.success.successes, s.all.success.trials, 100.0 * s.all.success.rate,
                     100.0 * s.all.success.low, 100.0 * s.all.success.high);
  out += fmt::format("{:<22} {:>6} {:>9} | {:^39} | {:^39}\n", "", "cases", "success",
                     "acquisition time [s]", "fuel [kg]");
  out += fmt::format(
      "{:<22} {:>6} {:>9} | {:>7} {:>7} {:>7} {:>7} {:>7} | {:>7} {:>7} {:>7} {:>7} {:>7}\n", "",
      "", "", "mean", "median", "p95", "p99", "max", "mean", "median", "p95", "p99", "max");
  out += Row("all", s.all);
  out += Row("Sun in view at start", s.sun_in_view);
  out += Row("Sun not in view", s.sun_not_in_view);
  if (s.eclipse_at_start.success.trials > 0) {
    out += Row("eclipse at start", s.eclipse_at_start);
    out += Row("sunlit at start", s.sunlit_at_start);
  }
  if (s.by_fault.size() > 1) {  // some case has a fault
    for (const auto& [name, group] : s.by_fault) {
      out += Row(name == "none" ? std::string("no fault") : name, group);
    }
    out += fmt::format("fault management (docs/faults.md): {:<22} {:>6} {:>9} {:>9} {:>12}\n", "",
                       "cases", "detected", "isolated", "median delay");
    for (const auto& [name, group] : s.by_fault) {
      if (name == "none") continue;
      out += fmt::format("{:<35} {:<22} {:>6} {:>9} {:>9} {:>10.1f} s\n", "", name,
                         group.success.trials, group.detected, group.isolated,
                         group.detection_delay_s.median);
    }
  }
  const auto& none = s.by_fault.front().second;
  out += fmt::format("fault-free cases with a detection (false alarms): {} of {}\n", none.detected,
                     none.success.trials);
  if (s.internal_failures > 0) {
    out +=
        fmt::format("internal failures (an error or a non-finite state; recorded as failed): {}\n",
                    s.internal_failures);
    for (const auto& c : s.first_internal_failures) {
      out += fmt::format("  case {}: {}: {}\n", c.case_index, c.failure,
                         RerunCommand(run, c.case_index));
    }
  }
  if (s.inconsistent_readings > 0) {
    out += fmt::format(
        "inconsistent readings (no Sun direction fits them; not steered by): {} control cycle{} in "
        "{} case{}\n",
        s.inconsistent_readings, s.inconsistent_readings == 1 ? "" : "s",
        s.cases_with_inconsistent_readings, s.cases_with_inconsistent_readings == 1 ? "" : "s");
  }
  out += "worst cases:\n";
  for (const auto& c : s.worst) {
    out += fmt::format(
        "  case {}: {}, {}, fuel {:.4f} kg, final pointing error {:.3f} deg: {}\n", c.case_index,
        c.success           ? std::string("success")
        : c.failure.empty() ? std::string("FAILURE")
                            : "FAILURE (" + c.failure + ")",
        c.acquisition_time_s ? fmt::format("acquisition {:.1f} s", *c.acquisition_time_s)
                             : std::string("no acquisition"),
        c.fuel_kg, c.final_pointing_err_deg, RerunCommand(run, c.case_index));
  }
  return out;
}

}  // namespace heliotrope::cli

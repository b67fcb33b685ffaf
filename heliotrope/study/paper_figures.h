#pragma once
/// The figures the paper prints (docs/specification.md §7), which heliotrope's studies and
/// its report compare with, and the one measure that turns an error map into the paper's
/// "peak errors in the band α_M … α_M + 4°" (its Figs. 6 and 7).

#include <vector>

#include "heliotrope/study/error_map.h"
#include "heliotrope/study/grid.h"

namespace heliotrope::study {

/// [deg] α_gr ≈ 60°: "for α ≤ α_gr (α_gr ≈ 60°) there are no recovery errors".
inline constexpr double kPaperAlphaGrDeg = 60.0;
/// [deg] The width of the band above α_M where the paper's error peaks lie.
inline constexpr double kPaperBandWidthDeg = 4.0;
/// [deg] Peak errors in that band: "up to 57° in α_C and up to 25° in φ_C" (Figs. 6, 7).
inline constexpr double kPaperBandAlphaErrDeg = 57.0;
inline constexpr double kPaperBandPhiErrDeg = 25.0;
/// [deg] The test turn's largest recovery errors: "≈ 57°" in α, "≈ 12°" in φ (Figs. 9, 10).
inline constexpr double kPaperTurnAlphaErrDeg = 57.0;
inline constexpr double kPaperTurnPhiErrDeg = 12.0;
/// The campaign: 10,000 arbitrary initial attitudes and rates, all of which the paper says
/// "confirmed" the sensor can be used (it prints no success rate).
inline constexpr long kPaperCampaignCases = 10000;

/// Whether a grid row at `alpha_deg` lies in the band [α_M, α_M + kPaperBandWidthDeg], or
/// above it (to kGridRoundingDeg, the grid's rounding).
constexpr bool InPaperBand(double alpha_deg, double alpha_m_deg) {
  return alpha_deg >= alpha_m_deg - kGridRoundingDeg &&
         alpha_deg <= alpha_m_deg + kPaperBandWidthDeg + kGridRoundingDeg;
}
constexpr bool AbovePaperBand(double alpha_deg, double alpha_m_deg) {
  return alpha_deg > alpha_m_deg + kPaperBandWidthDeg + kGridRoundingDeg;
}

/// The largest errors of the rows whose α lies in [α_M, α_M + kPaperBandWidthDeg] (to 1e-9°,
/// the grid's rounding), and where they are. No row in the band: all zero, `rows_in_band` 0.
struct BandPeaks {
  ErrorPeak alpha_err;  ///< [rad] with its α and φ [deg]
  ErrorPeak phi_err;    ///< [rad] with its α and φ [deg]
  long rows_in_band = 0;
};
BandPeaks PeaksInBand(const std::vector<ErrorMapRow>& rows, double alpha_m_deg);

}  // namespace heliotrope::study

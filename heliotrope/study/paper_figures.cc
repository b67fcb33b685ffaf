#include "heliotrope/study/paper_figures.h"

namespace heliotrope::study {

BandPeaks PeaksInBand(const std::vector<ErrorMapRow>& rows, double alpha_m_deg) {
  BandPeaks peaks;
  for (const ErrorMapRow& row : rows) {
    if (!InPaperBand(row.alpha_deg, alpha_m_deg)) continue;
    ++peaks.rows_in_band;
    if (row.max_alpha_err > peaks.alpha_err.value) {
      peaks.alpha_err = {row.max_alpha_err, row.alpha_deg, row.phi_at_alpha_err_deg};
    }
    if (row.max_phi_err > peaks.phi_err.value) {
      peaks.phi_err = {row.max_phi_err, row.alpha_deg, row.phi_at_phi_err_deg};
    }
  }
  return peaks;
}

}  // namespace heliotrope::study

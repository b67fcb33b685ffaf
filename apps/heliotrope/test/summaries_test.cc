// The readings' table (ReadingsText): one row per reading in degrees, the paper's row last.
#include "apps/heliotrope/summaries.h"

#include <gtest/gtest.h>

#include <string>

#include "heliotrope/math/angles.h"

namespace heliotrope::cli {
namespace {

study::ReadingResult Reading(const char* name, double band_deg, double above_deg, long above_rows,
                             double peak_at_deg, bool in_band) {
  study::ReadingResult r;
  r.name = name;
  r.exact_up_to_deg = 60.0;
  r.band.alpha_err.value = DegToRad(band_deg);
  r.band.phi_err.value = DegToRad(band_deg / 2.0);
  r.band.rows_in_band = 41;
  r.above_alpha_err_rad = DegToRad(above_deg);
  r.above_phi_err_rad = DegToRad(above_deg / 2.0);
  r.rows_above_band = above_rows;
  r.map_alpha_err = {DegToRad(80.0), peak_at_deg, 45.0};
  r.map_phi_err = {DegToRad(40.0), peak_at_deg, 45.0};
  r.peaks_in_band = in_band;
  return r;
}

TEST(ReadingsTextTest, OneRowPerReadingThenThePapers) {
  const std::string text = ReadingsText({Reading("as specified", 56.8, 80.7, 139, 80.8, false),
                                         Reading("cut", 56.8, 0.0, 0, 76.1, true)},
                                        72.13);
  EXPECT_NE(text.find("72.13 ... 76.13 deg"), std::string::npos) << text;
  EXPECT_NE(text.find("as specified"), std::string::npos);
  EXPECT_NE(text.find("56.8 / 28.4"), std::string::npos) << text;
  EXPECT_NE(text.find("80.7 / 40.4"), std::string::npos) << text;
  EXPECT_NE(text.find("80.8 / 80.8"), std::string::npos) << text;
  EXPECT_NE(text.find("57 / 25"), std::string::npos) << text;
  // The cut map has nothing above the band: a dash, not 0.
  const std::size_t cut = text.find("cut ");
  ASSERT_NE(cut, std::string::npos);
  const std::string cut_line = text.substr(cut, text.find('\n', cut) - cut);
  EXPECT_NE(cut_line.find(" - "), std::string::npos) << cut_line;
  EXPECT_NE(cut_line.find("yes"), std::string::npos) << cut_line;
  int lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, 2 + 2 + 1);  // title, header, two readings, the paper
}

TEST(ReadingsTextTest, AMapWithNoRowInTheBandShowsADashNotZero) {
  study::ReadingResult coarse = Reading("coarse", 0.0, 80.7, 9, 80.8, false);
  coarse.band.rows_in_band = 0;
  const std::string text = ReadingsText({coarse}, 72.13);
  const std::size_t at = text.find("coarse ");
  ASSERT_NE(at, std::string::npos) << text;
  const std::string line = text.substr(at, text.find('\n', at) - at);
  EXPECT_EQ(line.find("0.0 / 0.0"), std::string::npos) << line;
  EXPECT_NE(line.find("|             - |"), std::string::npos) << line;
}

}  // namespace
}  // namespace heliotrope::cli

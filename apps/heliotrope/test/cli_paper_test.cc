// The paper's figures, reproduced by scenarios/paper2019.toml through the commands that a user
// runs (docs/studies.md, "Reproducing the paper"), each within the acceptance given there:
// the error map exact up to alpha_gr = 60 deg with band peaks within 1 deg of 57 (alpha) and
// 2.5 deg of 25 (phi); the test turn within 2 deg of 57 and 12, and a success; every campaign
// case a success.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/heliotrope/test/cli_run.h"
#include "heliotrope/study/paper_figures.h"

namespace heliotrope::cli_test {
namespace {

const std::string kScenario = std::string(HELIOTROPE_SOURCE_DIR) + "/scenarios/paper2019.toml";

struct Row {
  double alpha_deg, alpha_err_deg, phi_err_deg, angle_err_deg;
};

std::vector<Row> ReadErrmap(const fs::path& csv) {
  std::istringstream in(Slurp(csv));
  std::string line;
  std::getline(in, line);  // header
  EXPECT_EQ(line, "alpha_deg,max_alpha_err_deg,max_phi_err_deg,max_angle_err_deg,lit_min,lit_max");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r{};
    char comma = 0;
    std::istringstream fields(line);
    fields >> r.alpha_deg >> comma >> r.alpha_err_deg >> comma >> r.phi_err_deg >> comma >>
        r.angle_err_deg;
    EXPECT_TRUE(fields) << line;
    rows.push_back(r);
  }
  return rows;
}

TEST(PaperScenario, ErrorMapIsExactUpToAlphaGrAndPeaksInTheBandAsThePaper) {
  const fs::path csv = TempDir() / "paper_errmap.csv";
  // A 0.1 deg x 0.5 deg grid from 55 deg: coarse enough for seconds, fine enough that the
  // band's last row is within 0.1 deg of alpha_M + 4 deg.
  const Result r = RunCli("errmap --config " + kScenario +
                          " --estimator paper --alpha-min 55 --phi-step 0.5 --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Row> rows = ReadErrmap(csv);
  ASSERT_EQ(rows.size(), 350u);
  double exact_up_to = 0.0, band_alpha = 0.0, band_phi = 0.0;
  bool exact = true;
  for (const Row& row : rows) {
    exact = exact && row.angle_err_deg <= 1e-6;
    if (exact) exact_up_to = row.alpha_deg;
    if (row.alpha_deg >= 72.13 && row.alpha_deg <= 76.13) {
      band_alpha = std::max(band_alpha, row.alpha_err_deg);
      band_phi = std::max(band_phi, row.phi_err_deg);
    }
  }
  EXPECT_DOUBLE_EQ(exact_up_to, study::kPaperAlphaGrDeg);
  EXPECT_NEAR(band_alpha, study::kPaperBandAlphaErrDeg, 1.0);
  EXPECT_NEAR(band_phi, study::kPaperBandPhiErrDeg, 2.5);
  // What the command prints is what the CSV holds.
  EXPECT_NE(r.out.find("for every alpha up to 60 deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("in the band alpha_M .. alpha_M + 4 = 72.13 .. 76.13 deg"),
            std::string::npos)
      << r.out;
}

TEST(PaperScenario, TestTurnErrsAsThePaperAndEndsOnTheSun) {
  const Result r = RunCli("simulate --config " + kScenario + " --estimator paper --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("success").get<bool>());
  EXPECT_NEAR(j.at("max_alpha_err_deg").get<double>(), study::kPaperTurnAlphaErrDeg, 2.0);
  EXPECT_NEAR(j.at("max_phi_err_deg").get<double>(), study::kPaperTurnPhiErrDeg, 2.0);
  EXPECT_LT(j.at("final_pointing_err_deg").get<double>(), 2.0);  // Fig. 11: on the Sun
}

TEST(PaperScenario, EveryCampaignCaseSucceeds) {
#if defined(__SANITIZE_ADDRESS__)
  const long cases = 1000;  // the sanitizers' build is ~10x slower: the first thousand
#else
  const long cases = study::kPaperCampaignCases;
#endif
  const fs::path dir = TempDir() / "paper_campaign";
  fs::remove_all(dir);
  const Result r = RunCli("campaign --config " + kScenario + " --estimator paper --cases " +
                          std::to_string(cases) + " --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir / "summary.json"));
  EXPECT_EQ(j.at("cases").get<long>(), cases);
  EXPECT_EQ(j.at("all").at("successes").get<long>(), cases);
}

// The scenario holds what `heliotrope reproduce` finds, rounded as its comments say.
TEST(PaperScenario, HoldsTheFittedAlphaM) {
  const Result r = RunCli("reproduce --part sensor --band-alpha-step 0.05 --band-phi-step 0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string key = "   alpha_M = ";
  const std::size_t at = r.out.find(key);
  ASSERT_NE(at, std::string::npos) << r.out;
  const double fitted_deg = std::stod(r.out.substr(at + key.size()));
  EXPECT_NEAR(fitted_deg, 72.13, 0.005) << r.out;
  EXPECT_NE(Slurp(kScenario).find("\nalpha_m_deg = 72.13\n"), std::string::npos);
  EXPECT_NE(Slurp(kScenario).find("\nsun_alpha_deg = 76.3\nsun_phi_deg = 306.0\n"),
            std::string::npos);
}

TEST(PaperScenario, TheReadingsTableEndsWithThePapersRow) {
  const Result r = RunCli("reproduce --part readings --readings-alpha-step 0.5 "
                          "--readings-phi-step 1 --config " + kScenario);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* row : {"as specified", "other root", "continuity", "inverting K, near root",
                          "modulus of the largest signed difference", "map cut at alpha_M + 4 deg",
                          "the paper (Figs. 6-7)"}) {
    EXPECT_NE(r.out.find(std::string("\n") + row), std::string::npos) << row << "\n" << r.out;
  }
  ExpectErrorLine(RunCli("reproduce --part fit"), "reproduce --part fit", {"--part", "fit"});
  ExpectErrorLine(RunCli("reproduce --band-alpha-step nan"), "reproduce --band-alpha-step nan",
                  {"--band-alpha-step", "nan"});
}

}  // namespace
}  // namespace heliotrope::cli_test

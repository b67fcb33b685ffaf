#include "heliotrope/io/campaign_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "heliotrope/io/cases_csv.h"

namespace heliotrope::io {
namespace {

namespace fs = std::filesystem;
using Kind = CampaignFolderError::Kind;

constexpr std::uint64_t kSeed = 7;
constexpr long kCases = 6;

class CampaignStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("heliotrope_store_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const char* name) const { return (dir_ / name).string(); }
  std::string Read(const char* name) const {
    std::ifstream in(dir_ / name, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  void Write(const char* name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }

  static campaign::CaseRecord Record(long k, std::string failure = "") {
    campaign::CaseRecord r;
    r.case_index = k;
    r.campaign_seed = kSeed;
    r.success = failure.empty();
    if (r.success) r.acquisition_time_s = 100.0 + static_cast<double>(k);
    r.fuel_kg = 0.01 * static_cast<double>(k + 1);
    r.sim_time_s = 200.0;
    r.failure = std::move(failure);
    return r;
  }

  // A campaign of kCases in which `done` are finished (fingerprint "fp").
  void WriteCampaign(const std::vector<long>& done) {
    CampaignStore store(dir_.string(), kSeed, kCases);
    store.Load("fp", false);
    Write("campaign.txt", "fp");
    store.OpenForAppend();
    for (const long k : done) store.Append(Record(k));
  }

  Kind KindOf(const std::string& fingerprint, bool resume) const {
    CampaignStore store(dir_.string(), kSeed, kCases);
    try {
      store.Load(fingerprint, resume);
    } catch (const CampaignFolderError& error) {
      return error.kind();
    }
    ADD_FAILURE() << "Load did not refuse the folder";
    return Kind::kUnreadable;
  }

  fs::path dir_;
};

TEST(CampaignFingerprintTest, HoldsCasesSeedAndEveryOtherResolvedKey) {
  Config config;
  config.resolved = {{"campaign.cases", "10000", "default"},
                     {"sensor.beta_deg", "60", "--set"},
                     {"campaign.seed", "1", "default"},
                     {"estimator.name", "\"model\"", "default"}};
  EXPECT_EQ(CampaignFingerprint(config, 300, 9),
            "cases = 300\nseed = 9\nsensor.beta_deg = 60\nestimator.name = \"model\"\n");
}

TEST_F(CampaignStoreTest, ANewCampaignHasEveryCaseToDoAndWritesItsRows) {
  Write("failures.csv", "stale");  // without its cases.csv: removed
  CampaignStore store(dir_.string(), kSeed, kCases);
  store.Load("fp", false);
  EXPECT_FALSE(fs::exists(Path("failures.csv")));
  EXPECT_EQ(store.Todo(), (std::vector<long>{0, 1, 2, 3, 4, 5}));
  store.OpenForAppend();
  store.Append(Record(3));
  store.Append(Record(0));
  store.Close();
  EXPECT_EQ(Read("cases.csv"),
            std::string(kCasesHeader) + "\n" + FormatCaseRow(Record(3)) + FormatCaseRow(Record(0)));
  EXPECT_EQ(store.Todo(), (std::vector<long>{1, 2, 4, 5}));
  EXPECT_EQ(store.loaded_cases(), 0);
}

TEST_F(CampaignStoreTest, AReasonIsWrittenBeforeItsRow) {
  CampaignStore store(dir_.string(), kSeed, kCases);
  store.Load("fp", false);
  store.OpenForAppend();
  std::vector<std::string> writes;
  const auto hook = [&](std::string_view what) {
    writes.emplace_back(what);
    if (what == "reason") {  // the row is not written yet
      EXPECT_EQ(Read("cases.csv"), std::string(kCasesHeader) + "\n");
    }
  };
  store.Append(Record(2, "it threw"), hook);
  store.Append(Record(4), hook);
  EXPECT_EQ(writes, (std::vector<std::string>{"reason", "row", "row"}));
  EXPECT_EQ(Read("failures.csv"),
            std::string(kFailuresHeader) + "\n" + FormatFailureRow(Record(2, "it threw")));
}

TEST_F(CampaignStoreTest, ResumingCutsTheRowAKillLeftAndKeepsTheFinishedCases) {
  WriteCampaign({0, 4, 2});
  const std::string whole = Read("cases.csv");
  Write("cases.csv", whole + FormatCaseRow(Record(5)).substr(0, 10));  // no newline: cut
  CampaignStore store(dir_.string(), kSeed, kCases);
  store.Load("fp", true);
  EXPECT_EQ(Read("cases.csv"), whole);
  EXPECT_EQ(store.loaded_cases(), 3);
  EXPECT_EQ(store.loaded_successes(), 3);
  EXPECT_EQ(store.Todo(), (std::vector<long>{1, 3, 5}));
  store.OpenForAppend();  // continues on the clean line, without a second header
  store.Append(Record(5));
  store.Close();
  EXPECT_EQ(Read("cases.csv"), whole + FormatCaseRow(Record(5)));
}

TEST_F(CampaignStoreTest, RefusesAFolderItCannotFinishAndChangesNothing) {
  WriteCampaign({1});
  const std::string cases = Read("cases.csv");
  EXPECT_EQ(KindOf("fp", false), Kind::kHoldsCampaign);
  EXPECT_EQ(KindOf("another", true), Kind::kOtherCampaign);
  Write("cases.csv", cases + "not a row\n");
  EXPECT_EQ(KindOf("fp", true), Kind::kUnusableRows);
  EXPECT_EQ(Read("cases.csv"), cases + "not a row\n");
  fs::remove(Path("campaign.txt"));
  EXPECT_EQ(KindOf("fp", true), Kind::kNoFingerprint);
  fs::create_directory(Path("summary.json"));
  EXPECT_EQ(KindOf("fp", true), Kind::kNotRegular);
}

TEST_F(CampaignStoreTest, AFailedWriteNamesTheFile) {
  CampaignStore store((dir_ / "missing").string(), kSeed, kCases);
  try {
    store.OpenForAppend();
    FAIL() << "opened a file in a missing folder";
  } catch (const CampaignWriteError& error) {
    EXPECT_NE(std::string(error.what()).find("cannot write " + (dir_ / "missing").string()),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace heliotrope::io

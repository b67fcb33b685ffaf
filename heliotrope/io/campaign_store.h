#pragma once
/// A campaign's folder (docs/campaign.md): campaign.txt, the fingerprint of what its results
/// depend on; cases.csv, one row per finished case, appended as cases finish; failures.csv,
/// the reason of each case that failed internally. A killed campaign loses at most the row
/// being written: --resume checks the fingerprint, cuts that partial row and runs the cases
/// still to do. The folder's lock, its creation and the signals are the caller's.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "heliotrope/campaign/runner.h"
#include "heliotrope/io/config.h"

namespace heliotrope::io {

/// What a campaign's results depend on (configuration, cases, seed), as its campaign.txt
/// holds it; a campaign resumes only into a folder whose campaign.txt matches line for line.
std::string CampaignFingerprint(const Config& config, long cases, std::uint64_t seed);

/// Why a campaign folder cannot be opened; what() is the detail (a FileError's or a
/// CasesCsvError's message, or empty), path() the file concerned.
class CampaignFolderError : public std::runtime_error {
 public:
  enum class Kind {
    kNotRegular,     ///< one of the folder's files is not a regular file
    kHoldsCampaign,  ///< cases.csv exists and resuming was not asked for
    kNoFingerprint,  ///< resuming, but campaign.txt is missing
    kOtherCampaign,  ///< resuming, but campaign.txt holds another fingerprint
    kUnreadable,     ///< resuming, but a file cannot be read
    kUnusableRows,   ///< resuming, but cases.csv or failures.csv holds what no run writes
  };
  CampaignFolderError(Kind kind, std::string path, const std::string& detail)
      : std::runtime_error(detail), kind_(kind), path_(std::move(path)) {}
  Kind kind() const { return kind_; }
  const std::string& path() const { return path_; }

 private:
  Kind kind_;
  std::string path_;
};

/// A file of the folder that cannot be opened or written: "cannot write PATH: REASON".
class CampaignWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The campaign of one folder (campaign.txt is written by the caller, after Load); one process
/// writes it at a time (the caller's lock).
class CampaignStore {
 public:
  /// The campaign of `cases` cases with `seed` in the existing folder `dir`; opens nothing.
  CampaignStore(std::string dir, std::uint64_t seed, long cases);
  CampaignStore(const CampaignStore&) = delete;
  CampaignStore& operator=(const CampaignStore&) = delete;
  ~CampaignStore();

  /// Reads the folder: with no cases.csv a new campaign (a stale failures.csv is removed);
  /// with one, only if `resume` and its campaign.txt is `fingerprint`: its finished cases
  /// are read and the partial rows a kill left are cut off. Throws CampaignFolderError, and
  /// then has changed nothing.
  void Load(const std::string& fingerprint, bool resume);

  /// Opens cases.csv for appending, writing its header when it is empty. Throws
  /// CampaignWriteError, as Append does.
  void OpenForAppend();

  /// Called after each write that Append makes: "reason" (failures.csv), "row" (cases.csv).
  /// Tests stop the process there.
  using WriteHook = std::function<void(std::string_view what)>;

  /// Appends `record` (one call at a time): for an internal failure its reason to
  /// failures.csv first (opened at the first), so that a case in cases.csv always has its
  /// reason; then its row, in one write, so that a kill loses at most this row.
  void Append(const campaign::CaseRecord& record, const WriteHook& hook = {});

  /// Closes the files (also done on destruction).
  void Close();

  /// The finished cases: those Load read, then those appended, in that order.
  const std::vector<campaign::CaseRecord>& records() const { return records_; }
  long loaded_cases() const { return loaded_; }  ///< of records(), read by Load
  long loaded_successes() const { return loaded_successes_; }
  /// The cases 0..cases-1 that records() does not hold, in order.
  std::vector<long> Todo() const;

  std::string cases_csv() const;
  std::string failures_csv() const;
  std::string fingerprint_txt() const;
  std::string summary_json() const;

 private:
  std::string dir_;
  std::uint64_t seed_;
  long cases_;
  int cases_fd_ = -1;
  int failures_fd_ = -1;
  std::vector<campaign::CaseRecord> records_;
  long loaded_ = 0, loaded_successes_ = 0;
};

}  // namespace heliotrope::io

#include "heliotrope/io/campaign_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>
#include <utility>

#include "heliotrope/io/cases_csv.h"
#include "heliotrope/io/files.h"

namespace heliotrope::io {
namespace {

namespace fs = std::filesystem;
using Kind = CampaignFolderError::Kind;

// The content of a campaign's regular file (a missing one reads as empty).
std::string ReadIfThere(const std::string& path) {
  if (!fs::exists(path)) return "";
  try {
    return ReadRegularFile(path);
  } catch (const FileError& error) {
    throw CampaignFolderError(Kind::kUnreadable, path, error.what());
  }
}

// Cuts `path` to its first `bytes` (a line a kill left without its newline), so that
// appending continues on a clean line.
void CutTo(const std::string& path, std::size_t bytes) {
  if (fs::exists(path) && fs::file_size(path) > bytes) fs::resize_file(path, bytes);
}

void WriteAll(int fd, const std::string& text, const std::string& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0)
      throw CampaignWriteError(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
    done += static_cast<std::size_t>(n);
  }
}

// Opens `path` for appending whole rows, writing `header` first when it is empty.
int OpenAppending(const std::string& path, const char* header) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw CampaignWriteError(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
  if (::lseek(fd, 0, SEEK_END) == 0) WriteAll(fd, std::string(header) + "\n", path);
  return fd;
}

}  // namespace

std::string CampaignFingerprint(const Config& config, long cases, std::uint64_t seed) {
  std::string text = fmt::format("cases = {}\nseed = {}\n", cases, seed);
  for (const ResolvedKey& key : config.resolved) {
    if (key.key == "campaign.cases" || key.key == "campaign.seed") continue;
    text += fmt::format("{} = {}\n", key.key, key.value);
  }
  return text;
}

CampaignStore::CampaignStore(std::string dir, std::uint64_t seed, long cases)
    : dir_(std::move(dir)), seed_(seed), cases_(cases) {}

CampaignStore::~CampaignStore() { Close(); }

std::string CampaignStore::cases_csv() const { return (fs::path(dir_) / "cases.csv").string(); }
std::string CampaignStore::failures_csv() const {
  return (fs::path(dir_) / "failures.csv").string();
}
std::string CampaignStore::fingerprint_txt() const {
  return (fs::path(dir_) / "campaign.txt").string();
}
std::string CampaignStore::summary_json() const {
  return (fs::path(dir_) / "summary.json").string();
}

void CampaignStore::Load(const std::string& fingerprint, bool resume) {
  for (const std::string& file : {cases_csv(), failures_csv(), fingerprint_txt(), summary_json()}) {
    try {
      RequireRegularOrMissing(file);
    } catch (const FileError& error) {
      throw CampaignFolderError(Kind::kNotRegular, file, error.what());
    }
  }
  if (!fs::exists(cases_csv())) {
    fs::remove(failures_csv());  // a stale one without its cases
    return;
  }
  if (!resume) throw CampaignFolderError(Kind::kHoldsCampaign, cases_csv(), "");
  if (!fs::exists(fingerprint_txt()))
    throw CampaignFolderError(Kind::kNoFingerprint, fingerprint_txt(), "");
  if (ReadIfThere(fingerprint_txt()) != fingerprint)
    throw CampaignFolderError(Kind::kOtherCampaign, fingerprint_txt(), "");
  FinishedCases finished;
  try {
    // (A missing failures.csv reads as empty: no case failed internally.)
    finished =
        ReadFinishedCases(ReadIfThere(cases_csv()), ReadIfThere(failures_csv()), seed_, cases_);
  } catch (const CasesCsvError& error) {
    throw CampaignFolderError(Kind::kUnusableRows, dir_, error.what());
  }
  CutTo(cases_csv(), finished.cases_bytes);
  CutTo(failures_csv(), finished.failures_bytes);
  records_ = std::move(finished.records);
  loaded_ = static_cast<long>(records_.size());
  for (const auto& r : records_) loaded_successes_ += r.success;
}

void CampaignStore::OpenForAppend() { cases_fd_ = OpenAppending(cases_csv(), kCasesHeader); }

void CampaignStore::Append(const campaign::CaseRecord& r, const WriteHook& hook) {
  if (!r.failure.empty()) {
    if (failures_fd_ < 0) failures_fd_ = OpenAppending(failures_csv(), kFailuresHeader);
    WriteAll(failures_fd_, FormatFailureRow(r), failures_csv());
    if (hook) hook("reason");
  }
  WriteAll(cases_fd_, FormatCaseRow(r), cases_csv());
  if (hook) hook("row");
  records_.push_back(r);
}

void CampaignStore::Close() {
  for (int* fd : {&cases_fd_, &failures_fd_}) {
    if (*fd >= 0) ::close(std::exchange(*fd, -1));
  }
}

std::vector<long> CampaignStore::Todo() const {
  std::set<long> done;
  for (const auto& r : records_) done.insert(r.case_index);
  std::vector<long> todo;
  for (long k = 0; k < cases_; ++k) {
    if (!done.count(k)) todo.push_back(k);
  }
  return todo;
}

}  // namespace heliotrope::io

// `heliotrope campaign`: the 10,000-case Monte Carlo proof (docs/specification.md §6), threaded, streamed to
// cases.csv as cases finish, resumable after any interruption.

#include <fcntl.h>
#include <fmt/format.h>

#ifdef HELIOTROPE_HAVE_MPI
#include <mpi.h>
#endif
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include "apps/heliotrope/campaign_report.h"
#include "apps/heliotrope/common.h"
#include "apps/heliotrope/folder_lock.h"
#include "apps/heliotrope/process.h"
#include "heliotrope/campaign/runner.h"
#include "heliotrope/campaign/summary.h"
#include "heliotrope/io/cases_csv.h"
#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"

namespace heliotrope::cli {
namespace {

namespace fs = std::filesystem;

// The content of a campaign's regular file (a missing one reads as empty).
std::string ReadFile(const fs::path& path) {
  if (!fs::exists(path)) return "";
  try {
    return io::ReadRegularFile(path.string());
  } catch (const io::FileError& error) {
    throw UsageError(fmt::format("--resume: {}", error.what()));
  }
}


// Cuts `path` to its first `bytes` (a line a kill left without its newline), so that
// appending continues on a clean line.
void CutTo(const fs::path& path, std::size_t bytes) {
  if (fs::exists(path) && fs::file_size(path) > bytes) fs::resize_file(path, bytes);
}

void WriteAll(int fd, const std::string& text, const fs::path& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0)
      throw UsageError(fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
    done += static_cast<std::size_t>(n);
  }
}

// Opens `path` for appending whole rows, writing `header` first when it is empty.
int OpenForAppend(const fs::path& path, const char* header) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
  if (fd < 0)
    throw UsageError(fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
  if (::lseek(fd, 0, SEEK_END) == 0) WriteAll(fd, std::string(header) + "\n", path);
  return fd;
}

// Progress on stderr: a bar redrawn in place on a terminal, a plain line every 5 s elsewhere.
class Progress {
 public:
  Progress(long total, long already)
      : total_(total), already_(already), tty_(::isatty(STDERR_FILENO) == 1) {
    thread_ = std::jthread([this](std::stop_token stop) { Loop(stop); });
  }
  ~Progress() {
    thread_.request_stop();
    thread_.join();
    if (std::uncaught_exceptions() == 0) Print(true);  // a failure says only why
  }
  void Count(bool success) {
    done_.fetch_add(1);
    if (success) successes_.fetch_add(1);
  }

 private:
  void Loop(std::stop_token stop) {
    auto last = std::chrono::steady_clock::now();
    while (!stop.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(tty_ ? 250 : 100));
      const auto now = std::chrono::steady_clock::now();
      if (tty_ || now - last >= std::chrono::seconds(5)) {
        Print(false);
        last = now;
      }
    }
  }
  void Print(bool final) {
    const long done = done_.load() + already_;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done_.load()) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(width * static_cast<double>(done) /
                                        static_cast<double>(std::max(1L, total_)));
    const std::string line =
        fmt::format("[{}{}] {}/{} ({:.0f}%) {:.0f} cases/s, ETA {:.1f} s, {} successes",
                    std::string(static_cast<std::size_t>(filled), '#'),
                    std::string(static_cast<std::size_t>(width - filled), '-'), done, total_,
                    100.0 * static_cast<double>(done) / static_cast<double>(std::max(1L, total_)),
                    rate, eta, successes_.load() + already_successes_);
    Note(tty_ ? fmt::format("\r{}{}", line, final ? "\n" : "") : line + "\n");
  }

 public:
  long already_successes_ = 0;

 private:
  long total_, already_;
  bool tty_;
  std::atomic<long> done_{0}, successes_{0};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::jthread thread_;
};

// The processes of an `mpirun` launch: rank 0 reads and writes every file and receives the
// rows the other ranks compute; without MPI (or outside mpirun) a world of one.
class World {
 public:
  World() {
#ifdef HELIOTROPE_HAVE_MPI
    if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
      if (provided < MPI_THREAD_SERIALIZED) {
        throw UsageError(
            "the MPI library does not allow calls from several threads (MPI_THREAD_SERIALIZED)");
      }
      active_ = true;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
    }
#endif
  }
  ~World() {
#ifdef HELIOTROPE_HAVE_MPI
    if (active_) MPI_Finalize();
#endif
  }
  int rank() const { return rank_; }
  int size() const { return size_; }

  // Rank 0's verdict (0: go on) and the cases still to run, from rank 0 to all.
  bool Share(int* status, [[maybe_unused]] std::vector<long>* todo) const {
#ifdef HELIOTROPE_HAVE_MPI
    if (!active_) return *status == 0;
    MPI_Bcast(status, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (*status != 0) return false;
    long n = static_cast<long>(todo->size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    todo->resize(static_cast<std::size_t>(n));
    MPI_Bcast(todo->data(), static_cast<int>(n), MPI_LONG, 0, MPI_COMM_WORLD);
#endif
    return *status == 0;
  }
  // A row (or, empty, "this rank is done") to rank 0.
  void Send([[maybe_unused]] const std::string& row) const {
#ifdef HELIOTROPE_HAVE_MPI
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, row.empty() ? kDone : kRow,
             MPI_COMM_WORLD);
#endif
  }
  // On rank 0: calls `row` for every row the other ranks send, until all are done.
  template <typename Fn>
  void Receive([[maybe_unused]] Fn&& row) const {
#ifdef HELIOTROPE_HAVE_MPI
    for (int done = 0; done < size_ - 1;) {
      MPI_Status status;
      MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      std::string text(static_cast<std::size_t>(count), '\0');
      MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      if (status.MPI_TAG == kDone) {
        ++done;
      } else {
        row(text);
      }
    }
#endif
  }

 private:
  static constexpr int kRow = 1, kDone = 2;
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

// Rank 0's preparation: folder, fingerprint, finished cases (on --resume), the open
// cases.csv and the cases still to run.
struct Prepared {
  std::optional<FolderLock> lock;  // held by rank 0 from before it reads until the summary
  fs::path dir, csv, failures_csv;
  int fd = -1;
  int failures_fd = -1;  // opened at the first internal failure
  std::vector<campaign::CaseRecord> records;
  std::vector<long> todo;
  long already_successes = 0;
};

Prepared Prepare(const CampaignOptions& o, const io::Config& config, long cases,
                 std::uint64_t seed) {
  Prepared p;
  p.dir = fs::path(o.out);
  EnsureFolder(o.out);
  p.csv = p.dir / "cases.csv";
  p.failures_csv = p.dir / "failures.csv";
  const fs::path stamp = p.dir / "campaign.txt";
  p.lock.emplace(o.out, "campaign.lock");  // before anything in the folder is read
  TestHook("campaign-locked");
  for (const fs::path& file : {p.csv, p.failures_csv, stamp, p.dir / "summary.json"}) {
    try {
      io::RequireRegularOrMissing(file.string());
    } catch (const io::FileError& error) {
      throw UsageError(fmt::format("--out {}: {}; remove it or choose another --out",
                                   io::OneLine(o.out), error.what()));
    }
  }
  const std::string fingerprint = CampaignFingerprint(config, cases, seed);
  if (!fs::exists(p.csv)) {
    fs::remove(p.failures_csv);  // a stale one without its cases
  } else {
    if (!o.resume) {
      throw UsageError(
          fmt::format("{} exists: add --resume to finish that campaign, or choose another --out",
                      io::OneLine(p.csv.string())));
    }
    if (!fs::exists(stamp)) {
      throw UsageError(fmt::format(
          "--resume: {} is missing, so what made {} cannot be checked; rerun the campaign into "
          "another --out",
          io::OneLine(stamp.string()), io::OneLine(p.csv.string())));
    }
    if (ReadFile(stamp) != fingerprint) {
      throw UsageError(
          fmt::format("--resume: the configuration, cases or seed differ from those in {}; resume "
                      "with the same options",
                      io::OneLine(stamp.string())));
    }
    try {
      // (A missing failures.csv reads as empty: no case failed internally.)
      io::FinishedCases finished =
          io::ReadFinishedCases(ReadFile(p.csv), ReadFile(p.failures_csv), seed, cases);
      CutTo(p.csv, finished.cases_bytes);
      CutTo(p.failures_csv, finished.failures_bytes);
      p.records = std::move(finished.records);
    } catch (const io::CasesCsvError& error) {
      throw UsageError(fmt::format("--resume: {}/{}; nothing was changed",
                                   io::OneLine(p.dir.string()), error.what()));
    }
  }
  WriteFileAtomically(stamp.string(), fingerprint);
  KeepCreatedOutputs();  // from here on the folder holds a campaign that --resume finishes
  p.fd = OpenForAppend(p.csv, io::kCasesHeader);
  std::set<long> done;
  for (const auto& r : p.records) {
    done.insert(r.case_index);
    p.already_successes += r.success;
  }
  for (long k = 0; k < cases; ++k) {
    if (!done.count(k)) p.todo.push_back(k);
  }
  if (!p.records.empty()) {
    Note(fmt::format("resuming: {} cases done, {} to run\n", p.records.size(), p.todo.size()));
  }
  return p;
}

}  // namespace

std::string RerunSuffix(const ConfigOptions& config) {
  std::string suffix;
  if (config.config_path) suffix += fmt::format(" --config {}", *config.config_path);
  for (const std::string& set : config.sets) suffix += fmt::format(" --set '{}'", set);
  if (config.estimator) suffix += fmt::format(" --estimator {}", *config.estimator);
  return suffix;
}

// What the campaign's results depend on; a resumed run must match it line for line.
std::string CampaignFingerprint(const io::Config& config, long cases, std::uint64_t seed) {
  std::string text = fmt::format("cases = {}\nseed = {}\n", cases, seed);
  for (const io::ResolvedKey& key : config.resolved) {
    if (key.key == "campaign.cases" || key.key == "campaign.seed") continue;
    text += fmt::format("{} = {}\n", key.key, key.value);
  }
  return text;
}

void RunCampaign(const CampaignOptions& o) {
  const WatchInterrupts watch;  // from the start: a signal now still ends the run cleanly
  TestHook("campaign-start");
  const std::string rerun_suffix = RerunSuffix(o.config);
  const World world;
  const io::Config config = Load(o.config);
  const long cases = o.cases.value_or(config.cases);
  const std::uint64_t seed = o.seed.value_or(config.campaign_seed);
  CheckCases(cases);

  // Rank 0 prepares and tells the others what to run (or that it failed, and why not).
  Prepared p;
  int status = 0;
  std::optional<UsageError> failure;
  if (world.rank() == 0) {
    try {
      p = Prepare(o, config, cases, seed);
    } catch (const UsageError& error) {
      status = 1;
      failure = error;
    }
  }
  if (!world.Share(&status, &p.todo)) {
    if (failure) throw *failure;
    throw ExitRequest{2};
  }
  // Each rank takes every size-th case still to run.
  std::vector<long> mine;
  for (std::size_t i = 0; i < p.todo.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(world.size())) == world.rank())
      mine.push_back(p.todo[i]);
  }

  const auto stop = [] { return Interrupted(); };
  if (world.rank() != 0) {
    campaign::RunCases(
        config.scenario, config.dispersion, seed, mine, o.threads,
        [&](const campaign::CaseRecord& r) {
          world.Send(io::FormatCaseRow(r) + (r.failure.empty() ? "" : io::FormatFailureRow(r)));
        },
        stop);
    world.Send("");
    return;
  }

  double simulated_s = 0.0;
  const auto start = std::chrono::steady_clock::now();
  {
    Progress progress(cases, static_cast<long>(p.records.size()));
    progress.already_successes_ = p.already_successes;
    std::mutex lock;  // rows from this rank's workers and from the other ranks
    const auto keep = [&](const campaign::CaseRecord& r) {
      const std::lock_guard<std::mutex> guard(lock);
      if (!r.failure.empty()) {
        // The reason first: a case in cases.csv then always has its reason on --resume.
        if (p.failures_fd < 0) p.failures_fd = OpenForAppend(p.failures_csv, io::kFailuresHeader);
        WriteAll(p.failures_fd, io::FormatFailureRow(r), p.failures_csv);
        TestHook("campaign-reason-written");
      }
      WriteAll(p.fd, io::FormatCaseRow(r),
               p.csv);  // one write per row: a kill loses at most this row
      TestHook("campaign-row-written");
      p.records.push_back(r);
      simulated_s += r.sim_time_s;
      progress.Count(r.success);
    };
    std::exception_ptr local_failure;
    std::thread local([&] {
      try {
        campaign::RunCases(config.scenario, config.dispersion, seed, mine, o.threads, keep, stop);
      } catch (...) {
        local_failure = std::current_exception();
      }
    });
    world.Receive([&](const std::string& text) {
      // The case's row, then (for an internal failure) its failures.csv row.
      const std::size_t end = text.find('\n');
      auto r = io::ParseCaseRow(std::string_view(text).substr(0, end));
      if (!r) return;
      if (end != std::string::npos && end + 1 < text.size()) {
        std::string_view rest = std::string_view(text).substr(end + 1);
        if (!rest.empty() && rest.back() == '\n') rest.remove_suffix(1);
        if (const auto row = io::ParseFailureRow(rest)) r->failure = row->reason;
      }
      keep(*r);
    });
    local.join();
    if (local_failure) std::rethrow_exception(local_failure);
  }
  ::close(p.fd);
  if (p.failures_fd >= 0) ::close(p.failures_fd);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (Interrupted() && static_cast<long>(p.records.size()) < cases) {
    Note(fmt::format("interrupted: {} of {} cases are in {}; {}\n", p.records.size(), cases,
                     io::OneLine(p.csv.string()), o.finish_hint));
    throw ExitRequest{130};
  }
  const campaign::CampaignSummary summary = campaign::Summarize(p.records);
  const CampaignRun run{
      cases,       seed,        o.threads * world.size(), static_cast<long>(p.todo.size()), wall_s,
      simulated_s, rerun_suffix};
  WriteFileAtomically((p.dir / "summary.json").string(), SummaryJson(summary, run));
  fmt::print("{}", SummaryTable(summary, run));
  if (world.size() > 1) fmt::print("({} MPI ranks of {} threads each)\n", world.size(), o.threads);
  if (summary.internal_failures > 0) {
    fmt::print("wrote {}, {} and {}\n", p.csv.string(), p.failures_csv.string(),
               (p.dir / "summary.json").string());
  } else {
    fmt::print("wrote {} and {}\n", p.csv.string(), (p.dir / "summary.json").string());
  }
}

void AddCampaignCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "campaign",
      "The Monte Carlo campaign (docs/specification.md section 6): random attitudes, rates and dispersions");
  auto options = std::make_shared<CampaignOptions>();
  AddConfigOptions(*command, options->config);
  command->add_option("--cases", options->cases, "Number of cases (default: campaign.cases, 10000)")
      ->check(IntegerIn(1, io::kMaxCases));
  command->add_option("--seed", options->seed, "Campaign seed (default: campaign.seed, 1)")
      ->check(IntegerIn(0, io::kMaxSeed));
  AddThreadsOption(*command, options->threads);
  AddEstimatorOption(*command, options->config);
  command->add_option("--out", options->out,
                      "Folder for cases.csv, summary.json, campaign.txt (default campaign)");
  command->add_flag("--resume", options->resume,
                    "Finish an interrupted campaign in --out: run only the missing cases");
  command->callback([options] { RunCampaign(*options); });
}

}  // namespace heliotrope::cli

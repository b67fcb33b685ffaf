// The campaign folder as a hostile user would treat it: two runs on one folder at once,
// files edited or replaced between runs, kills and signals at chosen moments (through the
// test-only HELIOTROPE_TEST_SIGNAL_AT hook), closed output pipes, and MPI ranks.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "apps/heliotrope/test/cli_run.h"

namespace {

using namespace heliotrope::cli_test;

// Starts `heliotrope ARGS…` directly (no shell, so the pid is the program's), with `hook` as
// HELIOTROPE_TEST_SIGNAL_AT (unless empty) and stdout/stderr on the given descriptors.
pid_t Start(const std::vector<std::string>& args, const std::string& hook, int out_fd,
            int err_fd) {
  std::vector<std::pair<std::string, std::string>> env;
  if (!hook.empty()) env.emplace_back("HELIOTROPE_TEST_SIGNAL_AT", hook);
  return StartCliOn(args, env, out_fd, err_fd);
}

int OpenFile(const fs::path& path) {
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
}

// The exit status of a finished child, 128 + signal for one killed by a signal.
int Wait(pid_t pid) {
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Every file of `dir` but the lock, by name, with its content.
std::map<std::string, std::string> Contents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename() == "campaign.lock" || !entry.is_regular_file()) continue;
    files[entry.path().filename().string()] = Slurp(entry.path());
  }
  return files;
}

// The case numbers of cases.csv's rows, as written (duplicates kept).
std::vector<long> CaseNumbers(const fs::path& csv) {
  std::vector<long> cases;
  const auto lines = Split(Slurp(csv));
  for (std::size_t i = 1; i < lines.size(); ++i) cases.push_back(std::stol(lines[i]));
  return cases;
}

std::string Untimed(const fs::path& json) {
  const std::string text = Slurp(json);
  return text.substr(0, text.find("\"timing\""));
}

const std::string kCases = "--cases 300 --seed 7";

TEST(CampaignFolderTest, ASecondRunOnAFolderInUseIsRefusedAtOnceAndTheFirstIsUnaffected) {
  const fs::path dir = TempDir() / "locked";
  const int out = OpenFile(TempDir() / "locked_out"), err = OpenFile(TempDir() / "locked_err");
  const pid_t first =
      Start({"campaign", "--cases", "300", "--seed", "7", "--threads", "2", "--out", dir.string()},
            "campaign-locked:STOP", out, err);
  int raw = 0;
  ASSERT_EQ(::waitpid(first, &raw, WUNTRACED), first);
  ASSERT_TRUE(WIFSTOPPED(raw)) << "the first run should have stopped holding the folder";
  // While it holds the folder: a fresh run and a --resume are refused, naming the holder.
  for (const std::string extra : {"", " --resume"}) {
    ExpectUsageError("campaign " + kCases + extra + " --out " + dir.string(),
                     {"in use by process " + std::to_string(first), dir.string()});
  }
#ifdef HELIOTROPE_MPIRUN
  {
    const std::string command = "ASAN_OPTIONS=detect_leaks=0 " + std::string(HELIOTROPE_MPIRUN) +
                                " --allow-run-as-root --oversubscribe -np 2 " + HELIOTROPE_CLI +
                                " campaign " + kCases + " --resume --out " + dir.string() +
                                " >/dev/null 2>" + (TempDir() / "locked_mpi").string();
    EXPECT_NE(std::system(command.c_str()), 0);
    const std::string mpi_err = Slurp(TempDir() / "locked_mpi");
    int errors = 0;
    for (const std::string& line : Split(mpi_err))
      errors += line.rfind("heliotrope: error:", 0) == 0;
    EXPECT_EQ(errors, 1) << mpi_err;
    EXPECT_NE(mpi_err.find("in use by process " + std::to_string(first)), std::string::npos)
        << mpi_err;
  }
#endif
  ::kill(first, SIGCONT);
  EXPECT_EQ(Wait(first), 0) << Slurp(TempDir() / "locked_err");
  ::close(out);
  ::close(err);
  std::vector<long> cases = CaseNumbers(dir / "cases.csv");
  std::sort(cases.begin(), cases.end());
  ASSERT_EQ(cases.size(), 300u);
  EXPECT_EQ(std::adjacent_find(cases.begin(), cases.end()), cases.end()) << "a case twice";
  EXPECT_EQ(cases.back(), 299);
  // The lock went with the process: the folder is free again.
  const Result again = RunCli("campaign " + kCases + " --resume --out " + dir.string());
  EXPECT_EQ(again.status, 0) << again.err;
}

TEST(CampaignFolderTest, ASecondReportOnAFolderInUseIsRefusedAtOnce) {
  const fs::path dir = TempDir() / "report_locked";
  ::setenv("HELIOTROPE_PYTHON", "/bin/true", 1);  // no figures: the folders are the point
  const int null = ::open("/dev/null", O_WRONLY);
  const pid_t first = Start({"report", "--cases", "3", "--threads", "2", "--out", dir.string()},
                            "campaign-locked:STOP", null, null);
  int raw = 0;
  ASSERT_EQ(::waitpid(first, &raw, WUNTRACED), first);
  ASSERT_TRUE(WIFSTOPPED(raw));
  const auto before = Contents(dir);
  ExpectUsageError("report --cases 3 --threads 2 --out " + dir.string(),
                   {"in use by process " + std::to_string(first), "report.lock"});
  EXPECT_EQ(Contents(dir), before);
  ::kill(first, SIGCONT);
  EXPECT_EQ(Wait(first), 0);
  ::close(null);
  EXPECT_EQ(CaseNumbers(dir / "campaign" / "cases.csv").size(), 3u);
  ::unsetenv("HELIOTROPE_PYTHON");
}

TEST(CampaignFolderTest, AKilledRunLeavesNoStaleLock) {
  const fs::path dir = TempDir() / "killed_lock";
  const int null = ::open("/dev/null", O_WRONLY);
  const pid_t killed = Start({"campaign", "--cases", "50", "--out", dir.string()},
                             "campaign-locked:KILL", null, null);
  EXPECT_EQ(Wait(killed), 128 + SIGKILL);
  ::close(null);
  ASSERT_TRUE(fs::exists(dir / "campaign.lock"));
  const Result r = RunCli("campaign --cases 50 --resume --out " + dir.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(CaseNumbers(dir / "cases.csv").size(), 50u);
}

// Each corruption of a finished campaign's folder, and what --resume must say about it.
TEST(CampaignFolderTest, ResumeRefusesAFolderItCannotTrustAndChangesNothing) {
  const fs::path good = TempDir() / "good";
  const std::string options = "campaign --cases 40 --seed 2 --threads 2 ";
  ASSERT_EQ(RunCli(options + "--out " + good.string()).status, 0);
  const std::vector<std::string> rows = Split(Slurp(good / "cases.csv"));
  ASSERT_EQ(rows.size(), 41u);
  const auto row_of = [&](long k) {
    for (const std::string& r : rows)
      if (r.rfind(std::to_string(k) + ",", 0) == 0) return r;
    return std::string();
  };
  // A row of case 7 whose fuel differs; a row for case 40 of a 40-case campaign.
  std::string conflicting = row_of(7);
  conflicting.replace(conflicting.find(",true,") + 6, 0, "9");
  std::string beyond = row_of(7);
  beyond.replace(0, 1, "40");
  struct Corruption {
    std::string name;
    std::string append;  // to cases.csv
    bool remove_stamp;
    std::string mention;
  };
  const std::vector<Corruption> corruptions = {
      {"duplicate", row_of(3) + "\n", false, "cases.csv:42: case 3 has a second row, a copy"},
      {"conflict", conflicting + "\n", false,
       "cases.csv:42: case 7 has a second row, different from"},
      {"beyond", beyond + "\n", false, "cases.csv:42: case 40 is beyond this campaign's 40 cases"},
      {"no_stamp", "", true, "campaign.txt is missing"},
  };
  for (const Corruption& c : corruptions) {
    const fs::path dir = TempDir() / ("bad_" + c.name);
    fs::create_directories(dir);
    for (const char* name : {"cases.csv", "campaign.txt", "summary.json"})
      fs::copy_file(good / name, dir / name);
    // Cut the last rows, so that a resume that went ahead would run cases.
    std::string text;
    for (std::size_t i = 0; i < rows.size(); ++i) text += rows[i] + "\n";
    std::ofstream(dir / "cases.csv", std::ios::binary) << text + c.append;
    if (c.remove_stamp) fs::remove(dir / "campaign.txt");
    const auto before = Contents(dir);
    ExpectUsageError(options + "--resume --out " + dir.string(), {c.mention});
    EXPECT_EQ(Contents(dir), before) << c.name << ": the folder changed";
  }
  // And under another configuration without the fingerprint: refused, not merged.
  const fs::path mixed = TempDir() / "bad_mixed";
  fs::create_directories(mixed);
  fs::copy_file(good / "cases.csv", mixed / "cases.csv");
  ExpectUsageError(options + "--resume --set dispersion.thrust_sigma=0.1 --out " + mixed.string(),
                   {"campaign.txt is missing"});
  EXPECT_FALSE(fs::exists(mixed / "campaign.txt"));
}

TEST(CampaignFolderTest, WhatIsNotARegularFileIsRefusedAtOnceNamingIt) {
  const fs::path good = TempDir() / "odd_good";
  ASSERT_EQ(RunCli("campaign --cases 20 --out " + good.string()).status, 0);
  struct Odd {
    std::string file;
    bool fifo;  // otherwise a folder
    std::string what;
  };
  for (const Odd& odd : std::vector<Odd>{{"cases.csv", true, "a FIFO"},
                                         {"failures.csv", true, "a FIFO"},
                                         {"campaign.txt", true, "a FIFO"},
                                         {"cases.csv", false, "a folder"},
                                         {"summary.json", false, "a folder"},
                                         {"campaign.lock", false, "not a regular file"}}) {
    const fs::path dir = TempDir() / ("odd_" + odd.file + (odd.fifo ? "_fifo" : "_dir"));
    fs::create_directories(dir);
    for (const char* name : {"cases.csv", "campaign.txt"}) {
      if (odd.file != name) fs::copy_file(good / name, dir / name);
    }
    if (odd.fifo) {
      ASSERT_EQ(::mkfifo((dir / odd.file).c_str(), 0644), 0);
    } else {
      fs::create_directories(dir / odd.file / "inside");
    }
    // `timeout`: a run that blocks on the FIFO fails the test instead of hanging it.
    const Result r = RunCli("campaign --cases 20 --resume --out " + dir.string(), "timeout 20 ");
    EXPECT_EQ(r.status, 2) << odd.file << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find((dir / odd.file).string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(odd.what), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }
}

TEST(CampaignFolderTest, ASignalAtAnyMomentEndsTheRunCleanlyAndResumeFinishesIt) {
  const fs::path whole = TempDir() / "sig_whole";
  const std::string options = "campaign --cases 200 --seed 4 --threads 2 ";
  ASSERT_EQ(RunCli(options + "--out " + whole.string()).status, 0);
  int n = 0;
  for (const std::string& hook :
       {std::string("campaign-start:TERM"), std::string("campaign-locked:TERM"),
        std::string("campaign-row-written:INT:1"), std::string("campaign-row-written:TERM:77"),
        std::string("campaign-row-written:KILL:150")}) {
    const fs::path dir = TempDir() / ("sig_" + std::to_string(n++));
    const Result r =
        RunCli(options + "--out " + dir.string(), "HELIOTROPE_TEST_SIGNAL_AT=" + hook + " ");
    if (hook.find("KILL") == std::string::npos) {
      EXPECT_EQ(r.status, 130) << hook << ": " << r.err;
      EXPECT_NE(r.err.find("interrupted"), std::string::npos) << hook << ": " << r.err;
      EXPECT_NE(r.err.find("--resume"), std::string::npos) << hook << ": " << r.err;
      EXPECT_FALSE(fs::exists(dir / "summary.json")) << hook;
    }
    const Result resumed = RunCli(options + "--resume --out " + dir.string());
    ASSERT_EQ(resumed.status, 0) << hook << ": " << resumed.err;
    std::vector<std::string> a = Split(Slurp(dir / "cases.csv")),
                             b = Split(Slurp(whole / "cases.csv"));
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << hook;
    EXPECT_EQ(Untimed(dir / "summary.json"), Untimed(whole / "summary.json")) << hook;
  }
}

TEST(CampaignFolderTest, AClosedOutputPipeStillLeavesTheSummary) {
  const fs::path whole = TempDir() / "pipe_whole";
  ASSERT_EQ(RunCli("campaign --cases 100 --out " + whole.string()).status, 0);
  for (const bool closed_stderr : {true, false}) {
    const fs::path dir = TempDir() / (closed_stderr ? "pipe_err" : "pipe_out");
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    ::close(fds[0]);  // nobody reads: every write to it fails
    const int file = OpenFile(TempDir() / "pipe_other");
    const pid_t pid = Start({"campaign", "--cases", "100", "--out", dir.string()}, "",
                            closed_stderr ? file : fds[1], closed_stderr ? fds[1] : file);
    ::close(fds[1]);
    ::close(file);
    const int status = Wait(pid);
    // A closed stderr loses only the progress; a closed stdout ends as SIGPIPE would (141)
    // after the files are written.
    EXPECT_EQ(status, closed_stderr ? 0 : 141) << closed_stderr;
    EXPECT_EQ(Untimed(dir / "summary.json"), Untimed(whole / "summary.json")) << closed_stderr;
  }
}

// A full disk, as a file-size limit (ulimit -f: writes fail with EFBIG): the campaign stops
// with one line naming the file and the reason, and --resume with room finishes it.
TEST(CampaignFolderTest, AFullDiskStopsTheRunWithOneLineAndResumeFinishesIt) {
  const fs::path whole = TempDir() / "full_whole", dir = TempDir() / "full";
  const std::string options = "campaign --cases 200 --threads 2 ";
  ASSERT_EQ(RunCli(options + "--out " + whole.string()).status, 0);
  const Result r = RunCli(options + "--out " + dir.string(), "ulimit -f 16; ");  // 8 KiB
  EXPECT_EQ(r.status, 2) << r.err;
  // One line says why; on a loaded machine the run may last past the 5 s after which a
  // campaign not on a terminal prints its progress ("[###---] k/N ..."), which is not an error.
  int error_lines = 0;
  for (const std::string& line : Split(r.err)) error_lines += line.rfind('[', 0) != 0;
  EXPECT_EQ(error_lines, 1) << r.err;
  EXPECT_NE(r.err.find("heliotrope: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find((dir / "cases.csv").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  ASSERT_LT(Slurp(dir / "cases.csv").size(), Slurp(whole / "cases.csv").size());
  const Result resumed = RunCli(options + "--resume --out " + dir.string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  std::vector<std::string> a = Split(Slurp(dir / "cases.csv")),
                           b = Split(Slurp(whole / "cases.csv"));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  EXPECT_EQ(Untimed(dir / "summary.json"), Untimed(whole / "summary.json"));
  // And a full stdout: an error, not a success.
  const int full =
      std::system((std::string(HELIOTROPE_CLI) + " config >/dev/full 2>/dev/null").c_str());
  EXPECT_TRUE(WIFEXITED(full) && WEXITSTATUS(full) == 2) << full;
}

#ifdef HELIOTROPE_MPIRUN
TEST(CampaignFolderTest, UnderMpiAnErrorIsPrintedOnce) {
  for (const std::string& bad : {std::string("--set sensor.beta_deg=100"),
                                 std::string("--cases abc"), std::string("--cases 0")}) {
    const std::string command = "ASAN_OPTIONS=detect_leaks=0 " + std::string(HELIOTROPE_MPIRUN) +
                                " --allow-run-as-root --oversubscribe -np 2 " + HELIOTROPE_CLI +
                                " campaign " + bad + " --out " + (TempDir() / "mpi_bad").string() +
                                " >/dev/null 2>" + (TempDir() / "mpi_bad_err").string();
    EXPECT_NE(std::system(command.c_str()), 0) << bad;
    const std::string err = Slurp(TempDir() / "mpi_bad_err");
    int errors = 0;
    for (const std::string& line : Split(err)) errors += line.rfind("heliotrope: error:", 0) == 0;
    EXPECT_EQ(errors, 1) << bad << "\n" << err;
  }
}
#endif

}  // namespace

#pragma once
// Running the `heliotrope` command (HELIOTROPE_CLI) from the CLI tests: its exit status,
// stdout and stderr, and the check every usage error must pass.

#include <errno.h>  // program_invocation_short_name
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "heliotrope/testing/scratch.h"

namespace heliotrope::cli_test {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out;
  std::string err;
  long max_rss_kb = 0;  ///< the command's peak resident memory (RunCliArgs only)
};

inline std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A folder of this test process's own: heliotrope_<test program>_<pid>, empty at the start.
inline fs::path TempDir() {
  static const heliotrope::testing::ScratchFolder dir(program_invocation_short_name);
  return dir.path();
}

/// Runs `heliotrope ARGS` with no input, in TempDir()/cwd, so that a default output folder
/// (campaign, results, report) would show up there. `prefix` goes before the program in the
/// shell command (environment settings, `timeout 20`).
inline Result RunCli(const std::string& args, const std::string& prefix = "") {
  static int counter = 0;
  const fs::path out = TempDir() / ("out" + std::to_string(counter));
  const fs::path err = TempDir() / ("err" + std::to_string(counter++));
  fs::create_directories(TempDir() / "cwd");
  const std::string command = "cd " + (TempDir() / "cwd").string() + " && " + prefix +
                              std::string(HELIOTROPE_CLI) + " " + args + " >" + out.string() +
                              " 2>" + err.string() + " </dev/null";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, Slurp(out), Slurp(err)};
}

/// Starts `heliotrope ARGS` (each argument passed as it is: no shell) in TempDir()/cwd with
/// `env` added to the environment, stdout and stderr on the descriptors given (a pipe, say);
/// returns its process id, which is the program's own.
inline pid_t StartCliOn(const std::vector<std::string>& args,
                        const std::vector<std::pair<std::string, std::string>>& env, int out_fd,
                        int err_fd) {
  fs::create_directories(TempDir() / "cwd");
  std::vector<std::string> argv = {HELIOTROPE_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> pointers;
  for (std::string& arg : argv) pointers.push_back(arg.data());
  pointers.push_back(nullptr);
  const std::string cwd = (TempDir() / "cwd").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in_fd = ::open("/dev/null", O_RDONLY);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(127);
    ::dup2(in_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    for (const auto& [name, value] : env) ::setenv(name.c_str(), value.c_str(), 1);
    ::execv(pointers[0], pointers.data());
    ::_exit(127);
  }
  return pid;
}

/// StartCliOn with stdout and stderr going to the files `out` and `err`.
inline pid_t StartCli(const std::vector<std::string>& args,
                      const std::vector<std::pair<std::string, std::string>>& env,
                      const fs::path& out, const fs::path& err) {
  const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const pid_t pid = StartCliOn(args, env, out_fd, err_fd);
  ::close(out_fd);
  ::close(err_fd);
  return pid;
}

/// Waits for a command StartCli started: its exit status (-1 if a signal ended it) and peak
/// resident memory. A command still running after `kill_after_s` is killed (a hung test ends).
inline Result WaitCli(pid_t pid, const fs::path& out, const fs::path& err,
                      int kill_after_s = 3600) {
  int raw = 0;
  rusage usage{};
  for (long waited_ms = 0;; waited_ms += 10) {
    const pid_t done = ::wait4(pid, &raw, WNOHANG, &usage);
    if (done == pid || (done < 0 && errno != EINTR)) break;
    if (waited_ms == 1000L * kill_after_s) ::kill(pid, SIGKILL);
    ::usleep(10000);
  }
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, Slurp(out), Slurp(err), usage.ru_maxrss};
}

/// Runs `heliotrope ARGS` as RunCli does, but with each argument passed as it is (no shell:
/// any character may be in it) and `env` added to its environment; also measures its peak
/// resident memory.
inline Result RunCliArgs(const std::vector<std::string>& args,
                         const std::vector<std::pair<std::string, std::string>>& env = {}) {
  static int counter = 0;
  const fs::path out = TempDir() / ("args_out" + std::to_string(counter));
  const fs::path err = TempDir() / ("args_err" + std::to_string(counter++));
  return WaitCli(StartCli(args, env, out, err), out, err);
}

inline int Lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

/// Exit status `status` and one line on stderr, "heliotrope: error: …", holding every mention.
inline void ExpectErrorLine(const Result& r, const std::string& args,
                            const std::vector<std::string>& mentions, int status = 2) {
  EXPECT_EQ(r.status, status) << args << "\n" << r.err;
  EXPECT_EQ(Lines(r.err), 1) << args << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("heliotrope: error: ", 0), 0u) << args << "\n" << r.err;
  for (const std::string& mention : mentions) {
    EXPECT_NE(r.err.find(mention), std::string::npos)
        << args << "\n'" << mention << "' not in: " << r.err;
  }
}

/// Exit status 2 and one line on stderr, "heliotrope: error: …", holding every mention.
inline void ExpectUsageError(const std::string& args, const std::vector<std::string>& mentions) {
  ExpectErrorLine(RunCli(args), args, mentions);
}

}  // namespace heliotrope::cli_test

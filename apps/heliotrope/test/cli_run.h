#pragma once
// Running the `heliotrope` command (HELIOTROPE_CLI) from the CLI tests: its exit status,
// stdout and stderr, and the check every usage error must pass.

#include <errno.h>  // program_invocation_short_name
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace heliotrope::cli_test {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out;
  std::string err;
};

inline std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A folder of this test process's own: heliotrope_<test program>_<pid>.
inline fs::path TempDir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("heliotrope_" + std::string(program_invocation_short_name) +
                                     "_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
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

inline int Lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

/// Exit status 2 and one line on stderr, "heliotrope: error: …", holding every mention.
inline void ExpectUsageError(const std::string& args, const std::vector<std::string>& mentions) {
  const Result r = RunCli(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_EQ(Lines(r.err), 1) << args << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("heliotrope: error: ", 0), 0u) << args << "\n" << r.err;
  for (const std::string& mention : mentions) {
    EXPECT_NE(r.err.find(mention), std::string::npos)
        << args << "\n'" << mention << "' not in: " << r.err;
  }
}

}  // namespace heliotrope::cli_test

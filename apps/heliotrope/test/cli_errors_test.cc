// Bad input to every command that takes --config/--set or writes --out: exit status 2, one
// line on stderr naming the key, argument or path, and no output left behind that looks
// complete. (config_keys_test covers every key's values; this covers the commands.)

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "apps/heliotrope/test/cli_run.h"

namespace {

using namespace heliotrope::cli_test;

// Each command with what it needs besides the configuration, its output kept in TempDir.
std::vector<std::string> Commands() {
  const std::string t = TempDir().string();
  return {"config",
          "simulate --out " + t + "/sim",
          "campaign --cases 3 --out " + t + "/campaign",
          "report --cases 3 --out " + t + "/report",
          "studies --out " + t + "/studies",
          "errmap --alpha-step 2 --phi-step 2 --out " + t + "/errmap.csv",
          "characteristic --step 1 --out " + t + "/characteristic.csv",
          "compare --alpha-step 5 --phi-step 5 --out " + t + "/compare.csv",
          "recover --currents 0.5,0.1,0.2,0.3",
          "currents --alpha 10"};
}

// Nothing written: no output of the commands above, no temporary file, no default folder.
void ExpectNothingWritten() {
  for (const char* name : {"sim", "campaign", "report", "studies", "errmap.csv",
                           "characteristic.csv", "compare.csv"}) {
    EXPECT_FALSE(fs::exists(TempDir() / name)) << name;
  }
  EXPECT_TRUE(fs::is_empty(TempDir() / "cwd"));
  for (const auto& entry : fs::recursive_directory_iterator(TempDir())) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
}

// `command` split at its spaces, then --out and `out` (which may hold any character).
std::vector<std::string> Split(const std::string& command, const std::string& out) {
  std::vector<std::string> args;
  for (std::size_t start = 0; start < command.size();) {
    const std::size_t end = std::min(command.find(' ', start), command.size());
    args.push_back(command.substr(start, end - start));
    start = end + 1;
  }
  args.push_back("--out");
  args.push_back(out);
  return args;
}

TEST(CliErrorsTest, EveryCommandRefusesBadKeysWithOneLine) {
  const std::vector<std::pair<std::string, std::string>> sets = {
      {"sensor.beta_deg=nan", "sensor.beta_deg = nan"},
      {"sensor.i_max=-inf", "sensor.i_max = -inf"},
      {"control.period_s=-1", "control.period_s = -1"},
      {"dispersion.adc_bits_min=25", "dispersion.adc_bits_min = 25"},
      {"initial.rate_deg_s=[1,nan,0]", "initial.rate_deg_s = [1, nan, 0]"},
      {"thrusters.custom=[[1,2,3]]", "thrusters.custom = [[1, 2, 3]]"},
      {"campaign.cases=2.5", "'campaign.cases' must be an integer"},
      {"sensor.colour=1", "unknown key 'sensor.colour'"},
      {"colour=1", "unknown key 'colour'"},
  };
  for (const std::string& command : Commands()) {
    for (const auto& [set, mention] : sets) {
      ExpectUsageError(command + " --set '" + set + "'", {"--set '" + set + "'", mention});
    }
  }
  ExpectNothingWritten();
}

TEST(CliErrorsTest, EveryCommandRefusesAMissingOrUnreadableConfigWithOneLine) {
  const fs::path folder = TempDir() / "folder.toml";
  fs::create_directories(folder);
  const fs::path utf8 = TempDir() / "utf8.toml";
  std::ofstream(utf8, std::ios::binary) << "[sensor]\nbeta_deg = \xff\xfe\n";
  const fs::path syntax = TempDir() / "syntax.toml";
  std::ofstream(syntax) << "[sensor]\n\nbeta_deg = = 60\n";
  const fs::path unknown = TempDir() / "unknown.toml";
  std::ofstream(unknown) << "[sensor]\nbeta_deg = 60\ncolour = \"red\"\n";
  const fs::path range = TempDir() / "range.toml";
  std::ofstream(range) << "[success]\nangle_deg = 200\n";
  const std::vector<std::pair<fs::path, std::vector<std::string>>> files = {
      {TempDir() / "missing.toml", {"missing.toml", "cannot read the file"}},
      {folder, {folder.string(), "it is a folder"}},
      {utf8, {utf8.string() + ":2", "not valid TOML"}},
      {syntax, {syntax.string() + ":3", "not valid TOML"}},
      {unknown, {unknown.string() + ":3", "unknown key 'sensor.colour'", "beta_deg"}},
      {range, {range.string() + ":2", "success.angle_deg = 200", "<= 180"}},
  };
  for (const std::string& command : Commands()) {
    for (const auto& [file, mentions] : files) {
      ExpectUsageError(command + " --config " + file.string(), mentions);
    }
  }
  ExpectNothingWritten();
}

// The finished file is renamed into place: a device or a FIFO there would be replaced by it,
// so each file command refuses one before any work.
TEST(CliErrorsTest, AnOutputFileThatIsADeviceOrAFifoIsRefused) {
  const fs::path fifo = TempDir() / "a_fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const std::string& target : {std::string("/dev/null"), fifo.string()}) {
    const std::string kind = target == "/dev/null" ? "a character device" : "a FIFO";
    for (const char* command :
         {"errmap --alpha-step 2 --phi-step 2 --out ", "characteristic --step 1 --out ",
          "compare --alpha-step 5 --phi-step 5 --out "}) {
      ExpectUsageError(command + target, {"--out " + target, "is " + kind, "not a regular file"});
    }
  }
  EXPECT_FALSE(fs::is_regular_file("/dev/null"));
  EXPECT_TRUE(fs::is_fifo(fifo));
  fs::remove(fifo);
  ExpectNothingWritten();
}

TEST(CliErrorsTest, AnUnwritableOutputFolderIsOneLineNamingThePathAndLeavesNothing) {
  // As root a read-only folder can still be written: a path beneath a regular file cannot.
  const fs::path file = TempDir() / "a_file";
  std::ofstream(file) << "keep me\n";
  const std::string below = (file / "sub").string();
  const fs::path folder = TempDir() / "a_folder";
  fs::create_directories(folder);
  const std::vector<std::string> commands = {
      "simulate --out " + below,
      "campaign --cases 3 --out " + below,
      "report --cases 3 --out " + below,
      "studies --out " + below,
      "errmap --alpha-step 2 --phi-step 2 --out " + below + "/errmap.csv",
      "characteristic --step 1 --out " + below + "/characteristic.csv",
      "compare --alpha-step 5 --phi-step 5 --out " + below + "/compare.csv",
      // A file command pointed at a folder.
      "errmap --alpha-step 2 --phi-step 2 --out " + folder.string(),
      "characteristic --step 1 --out " + folder.string(),
      "compare --alpha-step 5 --phi-step 5 --out " + folder.string(),
  };
  for (const std::string& command : commands) {
    const bool to_folder = command.find(folder.string()) != std::string::npos;
    ExpectUsageError(command, {"--out", to_folder ? folder.string() : below});
  }
  EXPECT_EQ(Slurp(file), "keep me\n");
  EXPECT_TRUE(fs::is_empty(folder));
  ExpectNothingWritten();
}

// The commands that write a folder, and those that write one file, with small work each.
const std::vector<std::string> kFolderCommands = {"simulate", "campaign --cases 3",
                                                  "report --cases 3", "studies"};
const std::vector<std::string> kFileCommands = {"characteristic --step 1",
                                                "errmap --alpha-step 2 --phi-step 2",
                                                "compare --alpha-step 5 --phi-step 5"};

// Every --out command given `out` (a folder, or for the file commands out + ".csv"): exit 2,
// one line naming the path (its first 60 characters: a long one may be cut) and `reason`.
void ExpectEveryOutCommandRefuses(const std::string& folder, const std::string& file,
                                  const std::string& reason) {
  for (const std::string& command : kFolderCommands) {
    const Result r = RunCliArgs(Split(command, folder));
    ExpectErrorLine(r, command + " --out " + folder.substr(0, 80), {folder.substr(0, 60), reason});
  }
  for (const std::string& command : kFileCommands) {
    const Result r = RunCliArgs(Split(command, file));
    ExpectErrorLine(r, command + " --out " + file.substr(0, 80), {file.substr(0, 60), reason});
  }
}

TEST(CliErrorsTest, FilesystemErrorsAreOneLineWithThePathAndTheReasonAndLeaveNothing) {
  // Limits that root cannot bypass. NAME_MAX is 255 and PATH_MAX 4096 (with the final NUL):
  // a name of 300 characters; a folder of 4,085 characters, which can be created but whose
  // files' names pass PATH_MAX; and a path of more than 4,096.
  const fs::path base = TempDir() / "limits";
  fs::create_directories(base);
  std::string deep = base.string();
  while (4085 - deep.size() > 202) deep += "/" + std::string(200, 'd');
  deep += "/" + std::string(4085 - deep.size() - 1, 'e');
  ASSERT_EQ(deep.size(), 4085u);
  const std::string longer = deep + "/" + std::string(200, 'f');
  const std::string name = (base / std::string(300, 'n')).string();
  for (const std::string& out : {deep, longer, name}) {
    // The file commands need an existing folder: the deep one exists for them (made here).
    const std::string file = out == deep ? deep + "/x.csv" : out + ".csv";
    if (out == deep) {
      for (const std::string& command : kFolderCommands) {
        ExpectErrorLine(RunCliArgs(Split(command, out)), command + " --out <deep>",
                        {out.substr(0, 60), "File name too long"});
        EXPECT_TRUE(fs::is_empty(base)) << command << " left folders behind";
      }
      fs::create_directories(deep);
      for (const std::string& command : kFileCommands) {
        ExpectErrorLine(RunCliArgs(Split(command, file)), command + " --out <deep>/x.csv",
                        {file.substr(0, 60), "File name too long"});
      }
      EXPECT_TRUE(fs::is_empty(deep));
      fs::remove_all(base / std::string(200, 'd'));
    } else {
      ExpectEveryOutCommandRefuses(out, file, "File name too long");
    }
    EXPECT_TRUE(fs::is_empty(base));
  }
  // A folder of the kernel's, where nobody may create anything.
  if (fs::is_directory("/sys") && ::mkdir("/sys/heliotrope_test", 0755) != 0) {
    ExpectEveryOutCommandRefuses("/sys/heliotrope_test", "/sys/heliotrope_test.csv", "/sys");
    EXPECT_FALSE(fs::exists("/sys/heliotrope_test.csv"));
  }
  // An immutable folder (chattr +i binds root too; a container may not allow setting it).
  const fs::path frozen = TempDir() / "frozen";
  fs::create_directories(frozen);
  const std::string chattr = "chattr +i " + frozen.string() + " 2>/dev/null";
  if (std::system(chattr.c_str()) == 0) {
    ExpectEveryOutCommandRefuses((frozen / "sub").string(), (frozen / "x.csv").string(),
                                 "Operation not permitted");
    ExpectEveryOutCommandRefuses(frozen.string(), (frozen / "y.csv").string(),
                                 "Operation not permitted");
    EXPECT_TRUE(fs::is_empty(frozen));
    EXPECT_EQ(std::system(("chattr -i " + frozen.string()).c_str()), 0);
  }
  ExpectNothingWritten();
}

TEST(CliErrorsTest, AFailedCommandRemovesTheFoldersItMadeAndNoOthers) {
  // Case 4 of seed 1 with 15 deg thruster misalignment has no thruster for one axis: the run
  // refuses it after --out was made (the folder and its new parents go; older ones stay).
  const fs::path kept = TempDir() / "kept";
  fs::create_directories(kept);
  std::ofstream(kept / "mine.txt") << "mine\n";
  const std::string misaligned = "--set dispersion.thruster_misalignment_sigma_deg=15";
  for (const fs::path& out : {TempDir() / "new" / "a" / "b", kept / "x" / "y", kept}) {
    ExpectUsageError("simulate --case 4 " + misaligned + " --out " + out.string(),
                     {"thrusters", "+Z"});
  }
  EXPECT_FALSE(fs::exists(TempDir() / "new"));
  EXPECT_FALSE(fs::exists(kept / "x"));
  EXPECT_EQ(Slurp(kept / "mine.txt"), "mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(kept), fs::directory_iterator()), 1);

  // studies into an older folder, where errmap.csv cannot be written (a folder holds the
  // name of its temporary): the characteristic.csv it wrote goes too.
  const fs::path older = TempDir() / "older";
  fs::create_directories(older / "errmap.csv.partial");
  ExpectUsageError("studies --out " + older.string(),
                   {(older / "errmap.csv").string(), "Is a directory"});
  EXPECT_EQ(std::distance(fs::directory_iterator(older), fs::directory_iterator()), 1);
  fs::remove(older / "errmap.csv.partial");
  fs::remove(older);

  // A report whose plotting program fails its check (before the work) exits with that
  // program's status and leaves nothing.
  const fs::path fake = TempDir() / "failing_plotter.sh";
  std::ofstream(fake) << "#!/bin/sh\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  const fs::path report = TempDir() / "report_unplotted";
  const Result r = RunCliArgs({"report", "--cases", "3", "--out", report.string()},
                              {{"HELIOTROPE_PYTHON", fake.string()}});
  ExpectErrorLine(r, "report with a failing plotter", {fake.string(), "--check", "status 3"}, 3);
  EXPECT_FALSE(fs::exists(report));
  ExpectNothingWritten();
}

TEST(CliErrorsTest, BadArgumentsAreRefusedBeforeAnythingIsWritten) {
  const std::string t = TempDir().string();
  ExpectUsageError("campaign --cases 0 --out " + t + "/campaign", {"--cases: '0'", "1..100000000"});
  ExpectUsageError("campaign --cases 1000000000000 --out " + t + "/campaign",
                   {"--cases: '1000000000000'", "1..100000000"});
  ExpectUsageError("campaign --cases 3 --seed -1 --out " + t + "/campaign",
                   {"--seed", "-1", "an integer 0..9223372036854775807"});
  ExpectUsageError("simulate --case 3 --seed -1",
                   {"--seed", "-1", "an integer 0..9223372036854775807"});
  ExpectUsageError("compare --seed -1", {"--seed", "-1", "an integer 0..9223372036854775807"});
  // report checks --cases before its studies, studies --estimator before its characteristic.
  ExpectUsageError("report --cases 0 --out " + t + "/report", {"--cases: '0'"});
  ExpectUsageError("studies --estimator kalman --out " + t + "/studies",
                   {"--estimator: 'kalman'", "one of:"});
  ExpectUsageError("simulate --set 'estimator.name=\"a\\nb\"'", {"estimator.name", "a\\nb"});
  ExpectNothingWritten();
}

TEST(CliErrorsTest, AFailedCampaignLeavesNoSummary) {
  // A campaign that cannot start (its --out holds a finished one and --resume is missing)
  // leaves the old results as they were.
  const fs::path dir = TempDir() / "finished";
  const Result first = RunCli("campaign --cases 3 --threads 1 --out " + dir.string());
  ASSERT_EQ(first.status, 0) << first.err;
  const std::string cases = Slurp(dir / "cases.csv"), summary = Slurp(dir / "summary.json");
  ExpectUsageError("campaign --cases 3 --threads 1 --set sensor.beta_deg=60 --out " + dir.string(),
                   {"--resume"});
  ExpectUsageError(
      "campaign --cases 3 --threads 1 --resume --set sensor.beta_deg=60 --out " + dir.string(),
      {"differ"});
  EXPECT_EQ(Slurp(dir / "cases.csv"), cases);
  EXPECT_EQ(Slurp(dir / "summary.json"), summary);
}

// Every option that takes an integer, with its range: the whole text must be that integer in
// decimal digits, or the command stops with exit status 2 naming the option and the text.
struct IntegerOption {
  std::string command;
  std::string option;
  std::string lo, hi;        // the range, both ends allowed
  std::string below, above;  // just outside it
};

const std::vector<IntegerOption>& IntegerOptions() {
  static const std::vector<IntegerOption> options = {
      {"albedo-orbit", "--threads", "1", "1024", "0", "1025"},
      {"campaign", "--cases", "1", "100000000", "0", "100000001"},
      {"campaign", "--seed", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"campaign", "--threads", "1", "1024", "0", "1025"},
      {"report", "--cases", "1", "100000000", "0", "100000001"},
      {"report", "--threads", "1", "1024", "0", "1025"},
      {"simulate", "--case", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"simulate", "--seed", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"compare", "--adc-bits", "0", "24", "-1", "25"},
      {"compare", "--seed", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"compare", "--threads", "1", "1024", "0", "1025"},
      {"errmap", "--threads", "1", "1024", "0", "1025"},
      {"fsw", "--case", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"fsw", "--seed", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"plant", "--case", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"plant", "--seed", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"replay", "--case", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"replay", "--frames", "2", "100000", "1", "100001"},
      {"replay", "--seed", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"reproduce", "--threads", "1", "1024", "0", "1025"},
      {"studies", "--threads", "1", "1024", "0", "1025"},
      {"sweep", "--cases", "1", "100000000", "0", "100000001"},
      {"sweep", "--seed", "0", "9223372036854775807", "-1", "9223372036854775808"},
      {"sweep", "--threads", "1", "1024", "0", "1025"},
  };
  return options;
}

// The commands, from `heliotrope --help`.
std::vector<std::string> CommandNames() {
  const Result help = RunCli("--help");
  std::vector<std::string> names;
  std::istringstream lines(help.out);
  bool listing = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Subcommands:", 0) == 0) {
      listing = true;
    } else if (listing && line.size() > 2 && line[0] == ' ') {
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
  }
  return names;
}

TEST(CliErrorsTest, EveryIntegerOptionHasARowAndEveryRowAnOption) {
  std::set<std::string> listed, found;
  for (const IntegerOption& o : IntegerOptions()) listed.insert(o.command + " " + o.option);
  const std::regex integer(R"(^\s+(--[a-z-]+) U?INT\b)");
  const std::vector<std::string> commands = CommandNames();
  EXPECT_GE(commands.size(), 10u);
  for (const std::string& command : commands) {
    std::istringstream lines(RunCli(command + " --help").out);
    std::smatch match;
    for (std::string line; std::getline(lines, line);) {
      if (std::regex_search(line, match, integer)) found.insert(command + " " + match[1].str());
    }
  }
  EXPECT_EQ(found, listed) << "an integer option without a row in IntegerOptions(), or a row "
                              "without its option";
}

TEST(CliErrorsTest, IntegerOptionsTakeOnlyTheWholeDecimalNumberInRange) {
  for (const IntegerOption& o : IntegerOptions()) {
    const std::vector<std::string> bad = {"",
                                          "010",
                                          "00",
                                          "-0",
                                          "0x10",
                                          "+5",
                                          "-1",
                                          "1e3",
                                          " 5",
                                          "5 ",
                                          "5.0",
                                          "18446744073709551616",
                                          "9223372036854775808",
                                          "99999999999999999999",
                                          o.below,
                                          o.above,
                                          "five"};
    for (const std::string& value : bad) {
      ExpectUsageError(o.command + " " + o.option + " '" + value + "'",
                       {o.option + ": '" + value + "' is not allowed", o.lo + ".." + o.hi});
    }
    // Both ends are taken: the command goes on to read its configuration, which stops it.
    for (const std::string& value : {o.lo, o.hi}) {
      ExpectUsageError(o.command + " " + o.option + " " + value + " --set colour=1",
                       {"unknown key 'colour'"});
    }
  }
  ExpectNothingWritten();
}

TEST(CliErrorsTest, TheLargestCaseAndSeedAreReadExactly) {
  const Result r = RunCli("simulate --case 9223372036854775807 --seed 9223372036854775807");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n9223372036854775807,9223372036854775807,"), std::string::npos) << r.out;
}

TEST(CliErrorsTest, TheEstimatorOptionIsNamedAsTyped) {
  const std::vector<std::string> commands = {"simulate", "campaign --cases 3", "errmap",
                                             "recover --currents 0.5,0.1,0.2,0.3"};
  for (const std::string& command : commands) {
    const Result r = RunCli(command + " --estimator bogus");
    ExpectUsageError(command + " --estimator bogus",
                     {"--estimator: 'bogus' is not allowed", "one of: paper"});
    EXPECT_EQ(r.err.find("--set"), std::string::npos) << r.err;
  }
  ExpectNothingWritten();
}

TEST(CliErrorsTest, HostileConfigurationsStopWithOneLine) {
  const fs::path deep = TempDir() / "deep.toml";
  {
    std::ofstream out(deep);
    for (int k = 0; k < 49999; ++k) out << "a.";
    out << "a = 1\n";
  }
  const fs::path fifo = TempDir() / "fifo.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string brackets = std::string(60000, '[') + std::string(60000, ']');
  for (const std::string& command : {std::string("config"), std::string("simulate")}) {
    ExpectUsageError(command + " --config " + deep.string(),
                     {deep.string() + ":1: ", "more than 16 dotted parts"});
    ExpectUsageError(command + " --config /dev/zero",
                     {"--config /dev/zero", "it is a character device"});
    ExpectUsageError(command + " --config /dev/urandom",
                     {"--config /dev/urandom", "it is a character device"});
    ExpectUsageError(command + " --config " + fifo.string(), {fifo.string(), "it is a FIFO"});
    ExpectUsageError(command + " --set 'sensor.beta_deg=" + brackets + "'",
                     {"--set 'sensor.beta_deg=[[[", "nested more than 16 deep"});
    ExpectUsageError(command + " --set sensor.beta_deg=1e400",
                     {"--set 'sensor.beta_deg=1e400'", "1e400 is not allowed: out of range"});
  }
  fs::remove(fifo);
  ExpectNothingWritten();
}

TEST(CliErrorsTest, EchoedArgumentsAreCutShort) {
  const std::string huge(100000, 'x');
  const std::string digits(100000, '7');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {huge, "unknown command 'xxx"},
      {"config " + huge, "not expected"},
      {"config --set sensor.beta_deg=" + huge, "--set 'sensor.beta_deg=xxx"},
      {"config --set " + huge + "=1", "unknown key 'xxx"},
      {"simulate --estimator " + huge, "--estimator: 'xxx"},
      {"campaign --threads " + digits, "--threads: '777"},
      {"currents --alpha " + huge, "--alpha"},
  };
  for (const auto& [args, part] : cases) {
    const Result r = RunCli(args);
    EXPECT_EQ(r.status, 2) << r.err.substr(0, 300);
    EXPECT_EQ(Lines(r.err), 1) << r.err.substr(0, 300);
    EXPECT_LT(r.err.size(), 500u) << r.err.substr(0, 300);
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err.substr(0, 300);
    EXPECT_NE(r.err.find("bytes)"), std::string::npos) << r.err.substr(0, 300);
  }
  ExpectNothingWritten();
}

}  // namespace

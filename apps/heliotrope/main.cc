// heliotrope: the command line. A thin layer: parse, call the library, print or write.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/process.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/io/format.h"
#include "heliotrope/version.h"  // generated from project(heliotrope VERSION ...)

namespace {

// "cannot remove '<path>': File name too long" from libstdc++'s "filesystem error: cannot
// remove: File name too long [<path>]".
std::string FilesystemErrorMessage(const std::filesystem::filesystem_error& e) {
  const std::string what = e.what();
  const std::string prefix = "filesystem error: ";
  std::string operation = "cannot use";
  const std::size_t end = what.find(": ", prefix.size());
  if (what.rfind(prefix + "cannot ", 0) == 0 && end != std::string::npos) {
    operation = what.substr(prefix.size(), end - prefix.size());
  }
  std::string message = fmt::format(
      "{} '{}': {}", operation, heliotrope::cli::ShownPath(e.path1().string()), e.code().message());
  if (!e.path2().empty()) {
    message += fmt::format(" (and '{}')", heliotrope::cli::ShownPath(e.path2().string()));
  }
  return message;
}

// "heliotrope: error: <line>" on stderr (rank 0's alone under mpirun: every rank meets the
// same errors in the options and the configuration); the status of a usage error.
int UsageErrorStatus(const std::string& line) {
  if (!heliotrope::cli::IsSecondaryMpiRank())
    heliotrope::cli::Note("heliotrope: error: " + heliotrope::io::OneLine(line) + "\n");
  return 2;
}

void AddCommands(CLI::App& app) {
  using namespace heliotrope::cli;
  AddConfigCommand(app);
  AddCurrentsCommand(app);
  AddRecoverCommand(app);
  AddCharacteristicCommand(app);
  AddErrmapCommand(app);
  AddStudiesCommand(app);
  AddSimulateCommand(app);
  AddCampaignCommand(app);
  AddSweepCommand(app);
  AddCompareCommand(app);
  AddReportCommand(app);
  AddReproduceCommand(app);
  AddEphemerisCommand(app);
  AddEnvironmentCommand(app);
  AddAlbedoCommand(app);
  AddAlbedoOrbitCommand(app);
  AddPlantCommand(app);
  AddFswCommand(app);
  AddReplayCommand(app);
}

// CLI11 would call an unknown command a missing one; say what was typed instead.
std::optional<int> RefuseUnknownCommand(const CLI::App& app, int argc, char** argv) {
  if (argc <= 1 || argv[1][0] == '-') return std::nullopt;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->check_name(argv[1]);
  if (known) return std::nullopt;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return UsageErrorStatus(
      fmt::format("unknown command '{}'; commands: {}", heliotrope::io::Shorten(argv[1]), names));
}

// Parses and runs the command; the exit status of an error or a request to stop, nothing
// when the command succeeded.
std::optional<int> ParseAndRun(CLI::App& app, int argc, char** argv) {
  using namespace heliotrope::cli;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11's own message may quote a whole argument (an unexpected one, a number it cannot
    // convert): cut as a whole.
    return UsageErrorStatus(heliotrope::io::Shorten(e.what(), 4 * heliotrope::io::kEchoBytes) +
                            " (see --help)");
  } catch (const ExitRequest& e) {
    if (e.remove_outputs) RemoveCreatedOutputs();
    return e.code;
  } catch (const UsageError& e) {
    RemoveCreatedOutputs();
    return UsageErrorStatus(e.what());
  } catch (const heliotrope::ParameterError& e) {
    RemoveCreatedOutputs();
    return UsageErrorStatus(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    // The OS refused (a name too long, an immutable file, a full disk): the user's to fix.
    RemoveCreatedOutputs();
    return UsageErrorStatus(FilesystemErrorMessage(e));
  } catch (const std::system_error& e) {
    // stdout or stderr closed early (a pipe into `head`): the files are written; end as a
    // process killed by SIGPIPE would, 128 + 13.
    if (e.code() == std::errc::broken_pipe) return 141;
    RemoveCreatedOutputs();
    if (std::string_view(e.what()).starts_with("cannot write to file"))  // fmt, on stdout
      return UsageErrorStatus(fmt::format("cannot write the output: {}", e.code().message()));
    Note(fmt::format("heliotrope: internal error: {}\n", heliotrope::io::OneLine(e.what())));
    return 1;
  } catch (const std::exception& e) {
    RemoveCreatedOutputs();
    fmt::print(stderr, "heliotrope: internal error: {}\n", heliotrope::io::OneLine(e.what()));
    return 1;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  heliotrope::cli::InstallSignalHandlers();  // first: no moment where a signal kills silently
  CLI::App app{
      "heliotrope: a four-cell pyramid sun sensor, its Sun recovery and the studies of "
      "Zhukov & Yaroshevsky (2019), Luna-Glob.",
      "heliotrope"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("heliotrope ") + heliotrope::kVersion);
  AddCommands(app);
  if (const auto status = RefuseUnknownCommand(app, argc, argv)) return *status;
  if (const auto status = ParseAndRun(app, argc, argv)) return *status;
  // What is still buffered for stdout: a pipe closed early, or a full disk, is not success.
  if (std::fflush(stdout) != 0) {
    if (errno == EPIPE) return 141;
    return UsageErrorStatus(fmt::format("cannot write the output: {}", std::strerror(errno)));
  }
  return 0;
}

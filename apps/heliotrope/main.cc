// heliotrope: the command line. A thin layer: parse, call the library, print or write.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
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

}  // namespace

int main(int argc, char** argv) {
  using namespace heliotrope::cli;
  InstallSignalHandlers();  // before anything else: no moment where a signal kills silently
  // Errors in the options or the configuration are the same on every MPI rank: rank 0 says.
  const bool quiet = IsSecondaryMpiRank();
  const auto usage_error = [quiet](const std::string& line) {
    if (!quiet) Note("heliotrope: error: " + heliotrope::io::OneLine(line) + "\n");
    return 2;
  };
  CLI::App app{
      "heliotrope: a four-cell pyramid sun sensor, its Sun recovery and the studies of "
      "Zhukov & Yaroshevsky (2019), Luna-Glob.",
      "heliotrope"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("heliotrope ") + heliotrope::kVersion);
  AddConfigCommand(app);
  AddCurrentsCommand(app);
  AddRecoverCommand(app);
  AddCharacteristicCommand(app);
  AddErrmapCommand(app);
  AddStudiesCommand(app);
  AddSimulateCommand(app);
  AddCampaignCommand(app);
  AddCompareCommand(app);
  AddReportCommand(app);
  // CLI11 would call an unknown command a missing one; say what was typed instead.
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->check_name(argv[1]);
    if (!known) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({})) {
        names += (names.empty() ? "" : ", ") + sub->get_name();
      }
      return usage_error(fmt::format("unknown command '{}'; commands: {}",
                                     heliotrope::io::Shorten(argv[1]), names));
    }
  }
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
    return usage_error(heliotrope::io::Shorten(e.what(), 4 * heliotrope::io::kEchoBytes) +
                       " (see --help)");
  } catch (const ExitRequest& e) {
    if (e.remove_outputs) RemoveCreatedOutputs();
    return e.code;
  } catch (const UsageError& e) {
    RemoveCreatedOutputs();
    return usage_error(e.what());
  } catch (const heliotrope::ParameterError& e) {
    RemoveCreatedOutputs();
    return usage_error(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    // The OS refused (a name too long, an immutable file, a full disk): the user's to fix.
    RemoveCreatedOutputs();
    return usage_error(FilesystemErrorMessage(e));
  } catch (const std::system_error& e) {
    // stdout or stderr closed early (a pipe into `head`): the files are written; end as a
    // process killed by SIGPIPE would, 128 + 13.
    if (e.code() == std::errc::broken_pipe) return 141;
    RemoveCreatedOutputs();
    if (std::string_view(e.what()).starts_with("cannot write to file"))  // fmt, on stdout
      return usage_error(fmt::format("cannot write the output: {}", e.code().message()));
    Note(fmt::format("heliotrope: internal error: {}\n", heliotrope::io::OneLine(e.what())));
    return 1;
  } catch (const std::exception& e) {
    RemoveCreatedOutputs();
    fmt::print(stderr, "heliotrope: internal error: {}\n", heliotrope::io::OneLine(e.what()));
    return 1;
  }
  // What is still buffered for stdout: a pipe closed early, or a full disk, is not success.
  if (std::fflush(stdout) != 0) {
    if (errno == EPIPE) return 141;
    return usage_error(fmt::format("cannot write the output: {}", std::strerror(errno)));
  }
  return 0;
}

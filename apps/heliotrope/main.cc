// heliotrope: the command line. A thin layer: parse, call the library, print or write.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "apps/heliotrope/common.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/io/format.h"

int main(int argc, char** argv) {
  using namespace heliotrope::cli;
  CLI::App app{
      "heliotrope: a four-cell pyramid sun sensor, its Sun recovery and the studies of "
      "Zhukov & Yaroshevsky (2019), Luna-Glob.",
      "heliotrope"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "heliotrope 0.1.0");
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
      fmt::print(stderr, "heliotrope: error: unknown command '{}'; commands: {}\n",
                 heliotrope::io::OneLine(heliotrope::io::Shorten(argv[1])), names);
      return 2;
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
    fmt::print(
        stderr, "heliotrope: error: {} (see --help)\n",
        heliotrope::io::OneLine(heliotrope::io::Shorten(e.what(), 4 * heliotrope::io::kEchoBytes)));
    return 2;
  } catch (const ExitRequest& e) {
    return e.code;
  } catch (const UsageError& e) {
    fmt::print(stderr, "heliotrope: error: {}\n", heliotrope::io::OneLine(e.what()));
    return 2;
  } catch (const heliotrope::ParameterError& e) {
    fmt::print(stderr, "heliotrope: error: {}\n", heliotrope::io::OneLine(e.what()));
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "heliotrope: internal error: {}\n", heliotrope::io::OneLine(e.what()));
    return 1;
  }
  return 0;
}

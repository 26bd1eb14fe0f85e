#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>

#include "cli/commands.h"
#include "core/cleanup.h"
#include "core/exit_code.h"
#include "core/suggest.h"
#include "core/version.h"

// Exit codes (DESIGN.md): 0 success, 1 internal error, 2 bad usage or bad input, 3 ran but
// produced no result; core/exit_code.h maps every failure to one of them.
int main(int argc, char** argv) {
  drillkit::InstallCleanupHandlers();
  CLI::App app("drillkit: models of rotary blasthole drills from field data", "drillkit");
  app.set_version_flag("--version", std::string("drillkit ") + drillkit::kVersion);
  app.require_subcommand(1);
  drillkit::cli::AddModelCommands(app);
  drillkit::cli::AddStrataCommands(app);
  drillkit::cli::AddSimulateCommand(app);
  drillkit::cli::AddSynthCommand(app);
  drillkit::cli::AddInspectCommand(app);
  drillkit::cli::AddMapCommands(app);
  drillkit::cli::AddFilterInfoCommand(app);
  drillkit::cli::AddDeriveCommand(app);
  drillkit::cli::AddObserveCommand(app);
  drillkit::cli::AddSpectrumCommand(app);
  drillkit::cli::AddFitCommand(app);
  drillkit::cli::AddValidateCommand(app);
  drillkit::cli::AddBatchCommands(app);
  drillkit::cli::AddReportCommand(app);
  drillkit::cli::AddMarginsCommand(app);
  drillkit::cli::AddTuneCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& done) {
    return app.exit(done);
  } catch (const CLI::ParseError& usage) {
    // One line, as for every other bad input (DESIGN.md's error policy). A first word that
    // names no subcommand is said so, with the nearest and the list.
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    const std::string first = argc > 1 ? argv[1] : "";
    if (!first.empty() && first[0] != '-' &&
        std::find(names.begin(), names.end(), first) == names.end()) {
      std::string all;
      for (const std::string& name : names) all += (all.empty() ? "" : ", ") + name;
      std::cerr << "drillkit: " << first << ": no such subcommand"
                << drillkit::DidYouMean(first, names) << " (subcommands: " << all << ")\n";
      return 2;
    }
    std::cerr << "drillkit: " << usage.what() << " (see --help)\n";
    return 2;
  } catch (...) {
    const drillkit::Failure failure = drillkit::DescribeCurrentException();
    std::cerr << "drillkit: " << failure.line << '\n';
    return failure.exit_code;
  }
  return 0;
}

#include "cli/run.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/help.h"
#include "core/exit_code.h"
#include "core/simd.h"
#include "core/standard_io.h"
#include "core/suggest.h"
#include "core/version.h"

namespace drillkit::cli {
// Exit codes (README.md): 0 success, 1 internal error, 2 bad usage or bad input, 3 ran but
// produced no result; core/exit_code.h maps every failure to one of them.
namespace {

// The options whose value "-" means standard output; any other "-" is standard input.
bool TakesAnOutput(const std::string& option) {
  return option == "-o" || option == "--output" || option == "--discards" || option == "--report" ||
         option == "--plot" || option == "--table";
}

// The arguments with "-" as an input replaced by the copy of standard input (its path in
// `standard_input`), the reports moved to standard error when "-" is an output.
std::vector<std::string> WithStandardStreams(std::vector<std::string> args,
                                             std::string& standard_input) {
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] != "-") continue;
    if (TakesAnOutput(args[i - 1])) {
      RouteReportsToStandardError();
    } else {
      standard_input = StandardInputPath();
      args[i] = standard_input;
    }
  }
  return args;
}

// A message about the copy of standard input names it as standard input.
std::string NamingStandardInput(std::string line, const std::string& standard_input) {
  if (standard_input.empty()) return line;
  for (std::size_t at = line.find(standard_input); at != std::string::npos;
       at = line.find(standard_input, at)) {
    line.replace(at, standard_input.size(), "standard input");
  }
  return line;
}

// The version, and which of the vector kernels this CPU runs (core/simd.h).
std::string VersionText() {
  std::string supported;
  for (const SimdTarget target : SupportedSimdTargets())
    supported += (supported.empty() ? "" : ", ") + std::string(SimdTargetName(target));
  return std::string("drillkit ") + kVersion +
         "\nvector kernels: " + std::string(SimdTargetName(ActiveSimdTarget())) +
         " (this CPU runs " + supported + "; DRILLKIT_SIMD chooses)";
}

}  // namespace

int RunDrillkit(const std::vector<std::string>& argv) {
  CLI::App app("drillkit: models of rotary blasthole drills from field data", "drillkit");
  app.set_version_flag("--version", VersionText);
  app.require_subcommand(1);
  AddModelCommands(app);
  AddStrataCommands(app);
  AddSimulateCommand(app);
  AddSynthCommand(app);
  AddInspectCommand(app);
  AddMapCommands(app);
  AddFilterInfoCommand(app);
  AddDeriveCommand(app);
  AddObserveCommand(app);
  AddSpectrumCommand(app);
  AddFitCommand(app);
  AddValidateCommand(app);
  AddBatchCommands(app);
  AddReportCommand(app);
  AddMarginsCommand(app);
  AddTuneCommand(app);
  AddRecognizeCommand(app);
  AddTrackCommand(app);
  AddHelpCommands(app);
  std::string standard_input;
  try {
    std::vector<std::string> args = WithStandardStreams(argv, standard_input);
    std::vector<char*> pointers;
    for (std::string& arg : args) pointers.push_back(arg.data());
    app.parse(static_cast<int>(pointers.size()), pointers.data());
  } catch (const CLI::Success& done) {
    return app.exit(done);
  } catch (const CLI::ParseError& usage) {
    // One line, as for every other bad input (core/exit_code.h). A first word that
    // names no subcommand is said so, with the nearest and the list.
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    const std::string first = argv.size() > 1 ? argv[1] : "";
    if (!first.empty() && first[0] != '-' &&
        std::find(names.begin(), names.end(), first) == names.end()) {
      std::string all;
      for (const std::string& name : names) all += (all.empty() ? "" : ", ") + name;
      std::cerr << "drillkit: " << first << ": no such subcommand" << DidYouMean(first, names)
                << " (subcommands: " << all << ")\n";
      return 2;
    }
    std::cerr << "drillkit: " << usage.what() << " (see --help)\n";
    return 2;
  } catch (...) {
    const Failure failure = DescribeCurrentException();
    std::cerr << "drillkit: " << NamingStandardInput(failure.line, standard_input) << '\n';
    return failure.exit_code;
  }
  return 0;
}

}  // namespace drillkit::cli

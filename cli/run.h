#pragma once

#include <string>
#include <vector>

namespace drillkit::cli {

// drillkit's command line, argv[0] the program's name: parses it, runs the subcommand and
// returns the exit code (README.md: 0 success, 1 internal error, 2 bad usage or bad input, 3
// ran but produced no result), every failure told in one line on standard error. What main
// runs, and what a batch worker runs for each step it is given.
int RunDrillkit(const std::vector<std::string>& argv);

}  // namespace drillkit::cli

#pragma once

#include <CLI/CLI.hpp>

namespace drillkit::cli {

// Adds `completion bash|zsh` and `man`, and ends every command's --help with an example and
// the exit codes. Call after every other command is added: all of them are generated from
// the application as it then stands.
void AddHelpCommands(CLI::App& app);

}  // namespace drillkit::cli

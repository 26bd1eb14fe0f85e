#pragma once

#include <ostream>
#include <string>

namespace drillkit {

// "-" in place of a file name: standard input for an input, standard output for an output
// of the text formats (observation tables, series, models, scenarios), so commands chain in
// a pipe: drillkit observe ... -o - | drillkit fit --observations - -o -.
inline bool IsStandardStream(const std::string& path) {
  return path == "-";
}

// Where an output named "-" goes: the process's standard output. Once
// RouteReportsToStandardError has run, std::cout (the commands' reports) goes to standard
// error instead, so that standard output carries only the data.
std::ostream& DataOutput();
void RouteReportsToStandardError();

// Standard input copied once to a scratch file (readers take paths, and some read twice),
// named with the extension its content says: ".json" for '{', ".las" for '~', ".xml" for
// '<', ".csv" otherwise. Removed at exit and on a stop signal. A second call is an
// InputError: standard input can be read once.
std::string StandardInputPath();
// Whether `path` is that copy (for messages to say "standard input").
bool IsStandardInputCopy(const std::string& path);
// `path` as a user gave it: "standard input" for the copy, "standard output" for "-".
std::string DisplayPath(const std::string& path);

}  // namespace drillkit

#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace drillkit::testing {

// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Writes `content` to `name` inside the folder and returns the full path.
  std::string Write(const std::string& name, const std::string& content) const;
  // Names of the entries in the folder, sorted.
  std::vector<std::string> Entries() const;

 private:
  std::filesystem::path path_;
};

// Result of running the drillkit binary.
struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs the built `drillkit` with `args` (each shell-quoted), capturing stdout and stderr,
// standard input read from `input_path`.
RunResult RunDrillkit(const std::vector<std::string>& args,
                      const std::string& input_path = "/dev/null");

// Runs `program` (a path, or a name found on PATH) in the same way.
RunResult RunProgram(const std::string& program,
                     const std::vector<std::string>& args,
                     const std::string& input_path = "/dev/null");

// Starts the built `drillkit` with `args` without waiting for it: standard input from
// /dev/null, output and error to the given files (or /dev/null where ""). Returns its pid.
pid_t StartDrillkit(const std::vector<std::string>& args,
                    const std::string& out_path = "",
                    const std::string& err_path = "");

// A run of the built `drillkit` measured: its peak resident memory and wall time, and
// whether it had to be killed for running past `limit_s` (a hang guard, not a timing test).
struct MeasuredRun {
  RunResult result;
  long peak_kb = 0;
  double seconds = 0.0;
  bool killed = false;
};
MeasuredRun RunDrillkitMeasured(const std::vector<std::string>& args, double limit_s);

// Whether the tests were built with the sanitizers (memory figures are then not the
// program's own).
bool Sanitized();

// A path under the source tree, e.g. SourcePath("samples/models/delta-mine-1990.json").
std::string SourcePath(const std::string& relative);

// The whole of a file as text ("" when it cannot be read).
std::string ReadText(const std::filesystem::path& path);

// The number of lines in `text` (a final line without '\n' counts).
int LineCount(const std::string& text);

}  // namespace drillkit::testing

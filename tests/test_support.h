#pragma once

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

// Runs the built `drillkit` with `args` (each shell-quoted), capturing stdout and stderr.
RunResult RunDrillkit(const std::vector<std::string>& args);

// A path under the source tree, e.g. SourcePath("samples/models/delta-mine-1990.json").
std::string SourcePath(const std::string& relative);

// The whole of a file as text ("" when it cannot be read).
std::string ReadText(const std::filesystem::path& path);

// The number of lines in `text` (a final line without '\n' counts).
int LineCount(const std::string& text);

}  // namespace drillkit::testing

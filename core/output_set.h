#pragma once

#include <functional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace drillkit {

// The outputs of one command, which appear together or not at all. Each is written to its
// temporary (`.NAME.tmp.PID` beside it, registered for removal on SIGINT, SIGTERM and
// SIGHUP); Commit renames them all into place once every one is complete. Until then the
// files at the final paths are left as they were, and destroying the set uncommitted (an
// exception, say) removes the temporaries. Every write, flush and close is checked: a full
// disk is an InputError naming the file. Adding an output first sweeps the stale
// temporaries of dead processes from its folder. An output named "-" is held in memory and
// written to standard output (DataOutput) on Commit.
class OutputSet {
 public:
  OutputSet() = default;
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Writes `path`'s content now, through `write`, into its temporary.
  void Write(const std::string& path, const std::function<void(std::ostream&)>& write);

  // The temporary for `path`, for a writer that is not a stream (a child process that
  // writes a file by name). The caller must have filled it completely before Commit.
  std::string Reserve(const std::string& path);

  // Renames every temporary over its path, in the order they were added. Throws an
  // InputError if a temporary is missing or a rename fails; the rest are then removed.
  void Commit();

 private:
  struct Entry {
    std::string path;
    std::string temporary;  // empty for standard output
    int slot = -1;
    std::string content;  // standard output's, until Commit
  };
  void Discard();

  std::vector<Entry> entries_;
};

}  // namespace drillkit

#include "core/output_set.h"

#include <filesystem>
#include <fstream>

#include "core/cleanup.h"
#include "core/error.h"
#include "core/standard_io.h"

namespace drillkit {

OutputSet::~OutputSet() {
  Discard();
}

void OutputSet::Discard() {
  for (const Entry& entry : entries_) {
    if (entry.temporary.empty()) continue;  // standard output: nothing written yet
    std::error_code ignored;
    std::filesystem::remove(entry.temporary, ignored);
    ReleaseTemporary(entry.slot);
  }
  entries_.clear();
}

std::string OutputSet::Reserve(const std::string& path) {
  if (path.empty()) throw InputError("", "output", "expected an output file name");
  if (IsStandardStream(path)) {
    throw InputError(path, "", "expected a file name: this output cannot go to standard output");
  }
  const std::filesystem::path target(path);
  for (const Entry& entry : entries_) {
    if (std::filesystem::path(entry.path).lexically_normal() == target.lexically_normal()) {
      throw InputError(path, "", "expected each output of a command to be a different file");
    }
  }
  const std::filesystem::path folder =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    throw InputError(path, "", "expected an existing folder " + folder.string() + " to write into");
  }
  if (std::filesystem::is_directory(target, error)) {
    throw InputError(path, "", "expected a file name, got a folder");
  }
  SweepStaleTemporaries(folder);
  Entry entry{path, TemporaryFor(target).string(), -1, ""};
  entry.slot = RegisterTemporary(entry.temporary);
  entries_.push_back(entry);
  return entry.temporary;
}

void OutputSet::Write(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (IsStandardStream(path)) {
    for (const Entry& entry : entries_) {
      if (IsStandardStream(entry.path)) {
        throw InputError(path, "", "expected at most one output on standard output");
      }
    }
    std::ostringstream out;
    write(out);
    entries_.push_back(Entry{path, "", -1, out.str()});
    return;
  }
  const std::string temporary = Reserve(path);
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw InputError(path, "",
                     "cannot create a file in " +
                         std::filesystem::path(temporary).parent_path().string() +
                         " (is the folder writable?)");
  }
  write(out);
  out.flush();
  const bool written = static_cast<bool>(out);
  out.close();
  if (!written || out.fail()) throw InputError(path, "", "writing failed (is the disk full?)");
}

void OutputSet::Commit() {
  for (const Entry& entry : entries_) {
    if (entry.temporary.empty()) continue;
    std::error_code error;
    if (!std::filesystem::is_regular_file(entry.temporary, error)) {
      const std::string path = entry.path;
      Discard();
      throw InputError(path, "", "the output was not written");
    }
  }
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].temporary.empty()) continue;  // after every file is in place
    std::error_code error;
    std::filesystem::rename(entries_[i].temporary, entries_[i].path, error);
    if (error) {
      const std::string path = entries_[i].path;
      entries_.erase(entries_.begin(), entries_.begin() + static_cast<long>(i));
      Discard();
      throw InputError(path, "",
                       "cannot move the finished file into place (" + error.message() + ")");
    }
    ReleaseTemporary(entries_[i].slot);
  }
  for (const Entry& entry : entries_) {
    if (!entry.temporary.empty()) continue;
    DataOutput() << entry.content << std::flush;
    if (!DataOutput()) throw InputError("-", "", "writing to standard output failed");
  }
  entries_.clear();
}

}  // namespace drillkit

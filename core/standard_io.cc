#include "core/standard_io.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "core/cleanup.h"
#include "core/error.h"

namespace drillkit {
namespace {

// The copy of standard input: its name keeps the extension readers dispatch on; registered
// for removal on a stop signal and removed at exit.
class InputCopy {
 public:
  explicit InputCopy(std::string path) : path_(std::move(path)), slot_(RegisterTemporary(path_)) {}
  ~InputCopy() {
    ::unlink(path_.c_str());
    ReleaseTemporary(slot_);
  }
  InputCopy(const InputCopy&) = delete;
  InputCopy& operator=(const InputCopy&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_;
};

std::unique_ptr<InputCopy>& StandardInputCopy() {
  static std::unique_ptr<InputCopy> copy;
  return copy;
}

}  // namespace

std::ostream& DataOutput() {
  static std::ostream out(std::cout.rdbuf());
  return out;
}

void RouteReportsToStandardError() {
  DataOutput();  // bound to standard output before std::cout moves
  std::cout.rdbuf(std::cerr.rdbuf());
}

std::string StandardInputPath() {
  if (StandardInputCopy()) {
    throw InputError("-", "", "expected standard input once: it is read by one input only");
  }
  std::string head(4096, '\0');
  std::cin.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::cin.gcount()));
  const std::size_t first = head.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  const char c = first == std::string::npos ? '\0' : head[first];
  const std::string extension = c == '{' ? ".json" : c == '~' ? ".las" : c == '<' ? ".xml" : ".csv";
  const std::filesystem::path target =
      std::filesystem::temp_directory_path() /
      ("drillkit-standard-input-" + std::to_string(::getpid()) + extension);
  auto copy = std::make_unique<InputCopy>(target.string());
  std::ofstream out(copy->path(), std::ios::binary | std::ios::trunc);
  out << head;
  if (std::cin) out << std::cin.rdbuf();
  out.close();
  if (!out) throw InputError("-", "", "cannot copy standard input to " + copy->path());
  StandardInputCopy() = std::move(copy);
  return StandardInputCopy()->path();
}

bool IsStandardInputCopy(const std::string& path) {
  return StandardInputCopy() && StandardInputCopy()->path() == path;
}

std::string DisplayPath(const std::string& path) {
  if (IsStandardInputCopy(path)) return "standard input";
  if (IsStandardStream(path)) return "standard output";
  return path;
}

}  // namespace drillkit

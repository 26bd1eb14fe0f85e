#include "core/error.h"

namespace drillkit {

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

namespace {

std::string Compose(const std::string& file,
                    const std::string& place,
                    const std::string& expected) {
  std::string line = file.empty() ? "<input>" : file;
  if (!place.empty()) line += ": " + place;
  line += ": " + expected;
  return OneLine(line);
}

}  // namespace

InputError::InputError(const std::string& file,
                       const std::string& place,
                       const std::string& expected)
    : Error(Compose(file, place, expected)), file_(file), place_(place), expected_(expected) {}

}  // namespace drillkit

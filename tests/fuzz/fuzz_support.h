#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include <unistd.h>

namespace drillkit::fuzz {

// The input as text.
inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Whether a scenario document names its strata by path (a file the reader would open).
inline bool NamesAFile(const nlohmann::json& scenario) {
  if (!scenario.is_object()) return false;
  for (const char* key : {"strata", "known_strata"}) {
    const auto it = scenario.find(key);
    if (it != scenario.end() && it->is_string()) return true;
  }
  return false;
}

// The input written to a file whose name ends in `extension` (readers that take paths),
// removed again when this goes out of scope.
class InputFile {
 public:
  InputFile(const std::uint8_t* data, std::size_t size, const std::string& extension)
      : path_((std::filesystem::temp_directory_path() /
               ("drillkit-fuzz-" + std::to_string(::getpid()) + extension))
                  .string()) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ~InputFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace drillkit::fuzz

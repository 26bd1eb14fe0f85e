#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace drillkit {

// SHA-256 (FIPS 180-4), for the provenance of fitted models: which input files, exactly.
class Sha256 {
 public:
  Sha256();
  void Update(std::string_view bytes);
  std::string HexDigest();  // finishes; 64 lower-case hex digits

 private:
  void Block(const unsigned char* block);
  std::uint32_t h_[8];
  unsigned char buffer_[64];
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;
};

// The digest of a file's bytes; throws drillkit::InputError when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace drillkit

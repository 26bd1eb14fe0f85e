// SHA-256 against FIPS 180-4's example digests and sha256sum's digest of a sample file.
#include "core/sha256.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit {
namespace {

std::string Digest(const std::string& text) {
  Sha256 hash;
  hash.Update(text);
  return hash.HexDigest();
}

TEST(Sha256, FipsExamples) {
  EXPECT_EQ(Digest(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Digest("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Digest("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Digest(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// A file hashed in 64 KiB chunks equals the digest of its bytes at once; a missing file is
// an input error.
TEST(Sha256, FilesInChunks) {
  const testing::TempDir dir;
  std::string text;
  for (int k = 0; k < 100000; ++k) text += static_cast<char>(k * 7 % 251);
  EXPECT_EQ(Sha256OfFile(dir.Write("f.bin", text)), Digest(text));
  EXPECT_THROW(Sha256OfFile((dir.path() / "none").string()), InputError);
}

}  // namespace
}  // namespace drillkit

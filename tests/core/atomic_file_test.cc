#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tests/test_support.h"

namespace drillkit {
namespace {

std::string Contents(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(WriteFileAtomically, WritesTheWholeFile) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "out.txt").string();
  WriteFileAtomically(path, [](std::ostream& out) { out << "complete\n"; });
  EXPECT_EQ(Contents(path), "complete\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"out.txt"});
}

TEST(WriteFileAtomically, FailureLeavesTheOldFileAndNoTemporary) {
  const testing::TempDir dir;
  const std::string path = dir.Write("out.txt", "old\n");
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("failed part way");
                                   }),
               std::runtime_error);
  EXPECT_EQ(Contents(path), "old\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"out.txt"});
}

}  // namespace
}  // namespace drillkit

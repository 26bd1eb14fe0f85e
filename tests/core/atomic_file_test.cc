#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tests/test_support.h"

namespace drillkit {
namespace {

TEST(WriteFileAtomically, WritesTheWholeFile) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "out.txt").string();
  WriteFileAtomically(path, [](std::ostream& out) { out << "complete\n"; });
  EXPECT_EQ(testing::ReadText(path), "complete\n");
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
  EXPECT_EQ(testing::ReadText(path), "old\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"out.txt"});
}

}  // namespace
}  // namespace drillkit

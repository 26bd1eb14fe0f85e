// RFC 4180 fields written and read back, and the bounded line of every text reader.
#include "core/csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "core/error.h"

namespace drillkit {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(Csv, FieldsWithDelimiterQuoteAndNewlineRoundTrip) {
  const std::vector<std::string> fields = {"plain", "a,b",  "say \"hi\"", "two\nlines",
                                           "",      " pad", "cr\r"};
  std::ostringstream out;
  WriteCsvRecord(out, fields);
  WriteCsvRecord(out, {"next", "row"});
  // RFC 4180 section 2: quoted where needed, quotes doubled.
  EXPECT_EQ(out.str(),
            "plain,\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",,\" pad\",\"cr\r\"\nnext,row\n");
  std::istringstream in(out.str());
  CsvReader reader(in, "t.csv");
  std::vector<std::string> read;
  ASSERT_TRUE(reader.Next(read));
  EXPECT_EQ(read, fields);
  EXPECT_EQ(reader.line(), 1u);
  ASSERT_TRUE(reader.Next(read));
  EXPECT_THAT(read, ElementsAre("next", "row"));
  EXPECT_EQ(reader.line(), 3u);  // the quoted newline made record 1 two lines
  EXPECT_FALSE(reader.Next(read));
}

TEST(Csv, CarriageReturnLineEndsAreDropped) {
  std::istringstream in("a,b\r\n1,2\r\n");
  CsvReader reader(in, "t.csv");
  std::vector<std::string> read;
  ASSERT_TRUE(reader.Next(read));
  EXPECT_THAT(read, ElementsAre("a", "b"));
  ASSERT_TRUE(reader.Next(read));
  EXPECT_THAT(read, ElementsAre("1", "2"));
}

TEST(Csv, UnclosedQuoteNamesTheLineItOpenedOn) {
  std::istringstream in("a,b\n1,\"open\n2,3\n");
  CsvReader reader(in, "t.csv");
  std::vector<std::string> read;
  ASSERT_TRUE(reader.Next(read));
  try {
    reader.Next(read);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("t.csv: line 2: expected a closing quote"));
  }
}

TEST(Csv, LineLongerThanTheLimitIsRefusedWithoutReadingItAll) {
  std::string huge(kMaxLineBytes + 10, 'x');
  huge += "\nrest\n";
  std::istringstream in(huge);
  std::string line;
  try {
    ReadBoundedLine(in, line, "big.csv", 1);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("big.csv: line 1: expected a line of at most 1048576"));
  }
  // Stopped at the limit: the rest of the line is still unread.
  EXPECT_EQ(static_cast<std::size_t>(in.tellg()), kMaxLineBytes + 1);
}

TEST(Csv, BoundedLineReadsLikeGetline) {
  std::istringstream in("one\n\nthree");
  std::string line;
  ASSERT_TRUE(ReadBoundedLine(in, line, "t", 1));
  EXPECT_EQ(line, "one");
  ASSERT_TRUE(ReadBoundedLine(in, line, "t", 2));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(ReadBoundedLine(in, line, "t", 3));
  EXPECT_EQ(line, "three");
  EXPECT_FALSE(ReadBoundedLine(in, line, "t", 4));
}

}  // namespace
}  // namespace drillkit

#include "acquisition/timestamp.h"

#include <gtest/gtest.h>

namespace drillkit::acquisition {
namespace {

// 2024-06-11T10:08:49Z is 1718100529 s after the epoch (date -u -d ... +%s).
TEST(ParseTimestamp, IsoForms) {
  EXPECT_DOUBLE_EQ(*ParseTimestamp("2024-06-11T10:08:49Z"), 1718100529.0);
  EXPECT_DOUBLE_EQ(*ParseTimestamp("2024-06-11 10:08:49"), 1718100529.0);
  EXPECT_DOUBLE_EQ(*ParseTimestamp("2024-06-11T10:08:49.25"), 1718100529.25);
  EXPECT_DOUBLE_EQ(*ParseTimestamp("2024-06-11T12:08:49+02:00"), 1718100529.0);
  EXPECT_DOUBLE_EQ(*ParseTimestamp("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_DOUBLE_EQ(*ParseTimestamp("2000-03-01T00:00:00Z"), 951868800.0);  // after a leap day
}

TEST(ParseTimestamp, RigExportForms) {
  // CME rig exports: a zero-led year and unpadded fields; day-first dates.
  EXPECT_DOUBLE_EQ(*ParseTimestamp("02024-11-5T10:09:37"), *ParseTimestamp("2024-11-05T10:09:37"));
  EXPECT_DOUBLE_EQ(*ParseTimestamp("03.11.2023 12:30:56"), *ParseTimestamp("2023-11-03T12:30:56"));
  EXPECT_DOUBLE_EQ(*ParseTimestamp("2024-11-15T8:45:29"), *ParseTimestamp("2024-11-15T08:45:29"));
}

TEST(ParseTimestamp, RejectsOtherText) {
  EXPECT_FALSE(ParseTimestamp("12.5").has_value());
  EXPECT_FALSE(ParseTimestamp("2024-13-01T00:00:00").has_value());
  EXPECT_FALSE(ParseTimestamp("2024-06-11T10:08:49 extra").has_value());
  EXPECT_FALSE(ParseTimestamp("").has_value());
}

}  // namespace
}  // namespace drillkit::acquisition

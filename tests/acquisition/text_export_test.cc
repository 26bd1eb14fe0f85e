#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "acquisition/recording.h"
#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit::acquisition {
namespace {

using ::testing::HasSubstr;

ChannelMap CsvMap(const std::string& index_column = "time_s") {
  ChannelMap map;
  map.csv.index_column = index_column;
  ChannelSpec feed;
  feed.column = "W";
  feed.quantity = Quantity::kFeedPressure;
  feed.name = "W";
  feed.unit = "psi";
  ChannelSpec speed;
  speed.column = "N";
  speed.quantity = Quantity::kRotarySpeed;
  speed.name = "N";
  speed.unit = "rpm";
  map.channels = {feed, speed};
  return map;
}

struct Read {
  std::vector<double> index, w, n;
  std::vector<std::pair<double, double>> gaps;
  double rate_hz = 0.0;
  std::vector<InvalidSpan> w_spans;
};

Read ReadAll(const std::string& path, const ChannelMap& map) {
  RecordingReader reader(path, map, "m.json");
  Read out;
  Block block;
  while (reader.Next(block, 64)) {
    out.index.insert(out.index.end(), block.index.begin(), block.index.end());
    out.w.insert(out.w.end(), block.channels[0].begin(), block.channels[0].end());
    out.n.insert(out.n.end(), block.channels[1].begin(), block.channels[1].end());
  }
  out.rate_hz = reader.info().sample_rate_hz;
  out.w_spans = reader.health()[0].spans();
  return out;
}

class Delimiters : public ::testing::TestWithParam<char> {};

TEST_P(Delimiters, ReadsRegularRows) {
  const char d = GetParam();
  std::ostringstream text;
  text << "time_s" << d << "W" << d << "N\n";
  for (int k = 0; k < 50; ++k) text << 0.1 * k << d << 1000 + 10 * k << d << 60 << "\n";
  const testing::TempDir dir;
  const Read r = ReadAll(dir.Write("log.csv", text.str()), CsvMap());
  EXPECT_NEAR(r.rate_hz, 10.0, 1e-9);
  ASSERT_EQ(r.w.size(), 50u);  // every row: the last one falls on the grid too
  for (std::size_t k = 0; k < r.w.size(); ++k) {
    EXPECT_NEAR(r.w[k], 1000.0 + 10.0 * k, 1e-9);
    EXPECT_NEAR(r.index[k], 0.1 * k, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(CommaSemicolonTab, Delimiters, ::testing::Values(',', ';', '\t'));

// Rows at uneven times are resampled linearly onto the nominal grid: a linear signal comes
// out exactly linear.
TEST(TextExport, UnevenRowsAreResampledLinearly) {
  std::ostringstream text;
  text << "time_s,W,N\n";
  double t = 0.0;
  for (int k = 0; k < 300; ++k) {
    text << t << "," << 2000.0 * t << "," << 50.0 + t << "\n";
    t += (k % 3 == 0) ? 0.13 : 0.085;  // median interval 0.085 s
  }
  const testing::TempDir dir;
  const Read r = ReadAll(dir.Write("uneven.csv", text.str()), CsvMap());
  EXPECT_NEAR(r.rate_hz, 1.0 / 0.085, 1e-6);
  for (std::size_t k = 0; k < r.w.size(); ++k) {
    EXPECT_NEAR(r.w[k], 2000.0 * r.index[k], 1e-6);
    EXPECT_NEAR(r.n[k], 50.0 + r.index[k], 1e-9);
  }
}

TEST(TextExport, GapsBecomeNaNAndAreReported) {
  std::ostringstream text;
  text << "time_s,W,N\n";
  for (int k = 0; k < 20; ++k) text << k << ",100,50\n";
  for (int k = 30; k < 40; ++k) text << k << ",100,50\n";
  const testing::TempDir dir;
  const Read r = ReadAll(dir.Write("gap.csv", text.str()), CsvMap());
  ASSERT_EQ(r.w.size(), 40u);
  EXPECT_TRUE(std::isnan(r.w[25]));
  EXPECT_EQ(r.w[15], 100.0);
  EXPECT_EQ(r.w[35], 100.0);
  bool gap = false;
  for (const auto& span : r.w_spans) {
    if (span.problem == Problem::kGap) {
      gap = true;
      EXPECT_DOUBLE_EQ(span.start_s, 19.0);
      EXPECT_DOUBLE_EQ(span.end_s, 30.0);
    }
  }
  EXPECT_TRUE(gap);
}

TEST(TextExport, Iso8601TimesAndDecimalCommas) {
  const std::string text =
      "stamp;W;N\n2024-06-11T10:00:00Z;1000,5;60\n2024-06-11T10:00:01Z;1001,5;60\n"
      "2024-06-11T10:00:02Z;1002,5;61\n2024-06-11T10:00:03Z;1003,5;61\n";
  ChannelMap map = CsvMap("stamp");
  map.csv.index = CsvLayout::Index::kTimestamp;
  const testing::TempDir dir;
  const Read r = ReadAll(dir.Write("iso.csv", text), map);
  ASSERT_EQ(r.w.size(), 4u);
  EXPECT_DOUBLE_EQ(r.index[3], 3.0);
  EXPECT_DOUBLE_EQ(r.w[3], 1003.5);
  EXPECT_DOUBLE_EQ(r.w[1], 1001.5);
}

TEST(TextExport, DepthIndexedRowsAreKeptAsTheyAre) {
  const std::string text = "depth_m,W,N\n10.0,1,2\n10.3,3,4\n11.5,5,6\n";
  ChannelMap map = CsvMap("depth_m");
  map.csv.index = CsvLayout::Index::kDepth;
  map.csv.index_unit = "m";
  const testing::TempDir dir;
  const Read r = ReadAll(dir.Write("depth.csv", text), map);
  ASSERT_EQ(r.index.size(), 3u);
  EXPECT_NEAR(r.index[1], 10.3 / 0.3048, 1e-9);
  EXPECT_EQ(r.w[2], 5.0);
}

std::string ErrorOf(const std::string& text, const ChannelMap& map = CsvMap()) {
  const testing::TempDir dir;
  const std::string path = dir.Write("bad.csv", text);
  try {
    ReadAll(path, map);
  } catch (const InputError& error) {
    return std::string(error.what()).substr(path.size() + 2);
  }
  return "";
}

TEST(BadTextExport, RaggedRow) {
  EXPECT_EQ(ErrorOf("time_s,W,N\n0,1,2\n0.1,1\n0.2,1,2\n"),
            "line 3: expected 3 cells as in the header, got 2");
}

TEST(BadTextExport, NonNumericCell) {
  EXPECT_EQ(ErrorOf("time_s,W,N\n0,1,2\n0.1,1,2\n0.2,abc,2\n"),
            "line 4, column 2 (W): expected a number, got \"abc\"");
}

TEST(BadTextExport, TimeGoingBackwards) {
  EXPECT_EQ(ErrorOf("time_s,W,N\n0,1,2\n0.2,1,2\n0.1,1,2\n"),
            "line 4, column 1: expected time to increase, but it goes from 0.200000 to 0.100000");
}

TEST(BadTextExport, MissingIndexColumnAndUnknownColumn) {
  EXPECT_EQ(ErrorOf("t,W,N\n0,1,2\n"), "line 1: expected an index column \"time_s\" in the header");
  ChannelMap map = CsvMap();
  map.channels[1].column = "RPM";
  const testing::TempDir dir;
  const std::string path = dir.Write("ok.csv", "time_s,W,N\n0,1,2\n1,1,2\n");
  EXPECT_THAT([&] { RecordingReader(path, map, "m.json"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr(path + ": line 1: expected a column \"RPM\" in the header")));
}

TEST(BadTextExport, BadTimestamp) {
  ChannelMap map = CsvMap();
  map.csv.index = CsvLayout::Index::kTimestamp;
  EXPECT_EQ(ErrorOf("time_s,W,N\n2024-01-01T00:00:00,1,2\nyesterday,1,2\n", map),
            "line 3, column 1 (time_s): expected a timestamp, got \"yesterday\"");
}

}  // namespace
}  // namespace drillkit::acquisition

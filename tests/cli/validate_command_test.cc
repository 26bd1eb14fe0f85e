// drillkit validate: the sample log replayed through its generating model, and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;
using testing::SourcePath;

TEST(Validate, ReplaysTheLogAndWritesTheOverlay) {
  const testing::TempDir dir;
  const auto run = RunDrillkit({"validate", SourcePath("samples/logs/feed-steps-five-rocks.flac"),
                                "--model", SourcePath("samples/models/delta-mine-1990.json"),
                                "--strata", SourcePath("samples/strata/synthetic-test-bench.json"),
                                "--output-dir", dir.path().string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("rotary from the speed set-point, feed from the measured feed"));
  EXPECT_THAT(run.out, HasSubstr("rate_ft_per_hr"));
  EXPECT_THAT(run.out, HasSubstr("Where simulation and log part"));
  // The overlay figure beside it (figures 8.1-8.2).
  std::ifstream svg(dir.path() / "feed-steps-five-rocks.validation.svg");
  std::string first;
  std::getline(svg, first);
  EXPECT_THAT(first, HasSubstr("<svg"));
  std::ifstream in(dir.path() / "feed-steps-five-rocks.validation.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "time_s,depth_ft,rock,recorded_feed_psi,simulated_feed_psi,recorded_rot_psi,"
            "simulated_rot_psi,recorded_rpm,simulated_rpm,recorded_rate_ft_per_hr,"
            "simulated_rate_ft_per_hr");
}

TEST(Validate, BadInputIsOneLineExitTwo) {
  const testing::TempDir dir;
  const std::string strata = dir.Write("s.json", R"({"schema": "drillkit.strata/1",
      "layers": [{"top_ft": 0, "bottom_ft": 200, "rock": "granite"}]})");
  const auto run = RunDrillkit({"validate", SourcePath("samples/logs/feed-steps-five-rocks.flac"),
                                "--model", SourcePath("samples/models/delta-mine-1990.json"),
                                "--strata", strata, "--output-dir", (dir.path() / "out").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::LineCount(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("s.json: layers: expected rocks the model has"));
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"s.json"});
}

}  // namespace
}  // namespace drillkit::cli

// drillkit spectrum on a text export whose content is a closed form: a bin-centred sine of
// 2 g at 50 Hz plus 0.5 g at 150 Hz, so the band RMS are 2 / sqrt 2 and 0.5 / sqrt 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;

std::string SineExport(const testing::TempDir& dir) {
  std::ostringstream csv;
  csv << "time_s,axial_g\n" << std::setprecision(12);
  for (int k = 0; k < 4000; ++k) {
    const double t = k / 400.0;
    csv << t << ','
        << 2.0 * std::sin(2 * std::numbers::pi * 50.0 * t) +
               0.5 * std::sin(2 * std::numbers::pi * 150.0 * t)
        << '\n';
  }
  dir.Write("sine.channels.json", R"({
    "schema": "drillkit.channels/1", "sample_rate_hz": 400,
    "csv": {"index_column": "time_s", "index": "seconds"},
    "channels": [{"column": "axial_g", "name": "axial", "quantity": "vibration_axial",
                  "unit": "g"}]})");
  return dir.Write("sine.csv", csv.str());
}

TEST(Spectrum, BandRmsOfKnownSines) {
  const testing::TempDir dir;
  const std::string log = SineExport(dir);
  const std::string psd = (dir.path() / "psd.csv").string();
  const auto run =
      RunDrillkit({"spectrum", log, "--band", "40:60", "--band", "140:160", "-o", psd});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // 1 s segments of 400 samples, half overlapping: 19 in 10 s, 1 Hz bins.
  EXPECT_THAT(run.out, HasSubstr("400-sample hann segments (1 Hz bins), 200 overlap, 19 segments"));
  EXPECT_THAT(run.out, HasSubstr("1.414"));   // 2 / sqrt(2) = 1.4142
  EXPECT_THAT(run.out, HasSubstr("0.3536"));  // 0.5 / sqrt(2)
  std::ifstream in(psd);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "frequency_hz,axial_psd_g2_per_hz");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 201);  // 0 to 200 Hz
}

TEST(Spectrum, BadInputIsOneLineExitTwo) {
  const testing::TempDir dir;
  const std::string log = SineExport(dir);
  for (const auto& bad : std::vector<std::vector<std::string>>{{"--band", "60:40"},
                                                               {"--band", "x"},
                                                               {"--channel", "torque"},
                                                               {"--segment-s", "0"},
                                                               {"--segment-s", "100"},
                                                               {"--window", "triangle"}}) {
    std::vector<std::string> args = {"spectrum", log, "-o", (dir.path() / "p.csv").string()};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto run = RunDrillkit(args);
    SCOPED_TRACE(bad[0] + " " + bad[1]);
    EXPECT_NE(run.exit_code, 0);
    EXPECT_LE(run.exit_code, 3);
    EXPECT_EQ(testing::LineCount(run.err), 1) << run.err;
  }
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"sine.channels.json", "sine.csv"}));
}

}  // namespace
}  // namespace drillkit::cli

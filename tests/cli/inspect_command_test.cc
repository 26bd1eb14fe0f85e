#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;
using testing::SourcePath;

TEST(Inspect, SampleLogWithItsSidecarMap) {
  const auto run = RunDrillkit({"inspect", SourcePath("samples/logs/feed-steps-five-rocks.flac")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("FLAC"));
  EXPECT_THAT(run.out, HasSubstr("rate:     100 Hz"));
  EXPECT_THAT(run.out, HasSubstr("feed_pressure"));
  // The bailing air transducer dies at 1500 s (the truth file's dead span).
  EXPECT_THAT(run.out, HasSubstr("first flat 1499.99-"));
  // Three rod changes at 32, 67 and 102 ft: 35 ft rods, 3 ft deck.
  EXPECT_THAT(run.out, HasSubstr("31.98"));
  EXPECT_THAT(run.out, HasSubstr("101.97           4"));
}

TEST(Inspect, WithoutAMapTheFileIsSurveyed) {
  const testing::TempDir dir;
  const std::string copy = (dir.path() / "lonely.flac").string();
  std::filesystem::copy_file(SourcePath("samples/logs/actuator-steps.flac"), copy);
  const auto run = RunDrillkit({"inspect", copy});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("FLAC"));
  EXPECT_THAT(run.out, HasSubstr("channel 0"));
  EXPECT_THAT(run.out, HasSubstr("drillkit map draft " + copy));
  // A command that needs the map says how to draft one.
  const auto observe = RunDrillkit({"derive", copy, "-o", (dir.path() / "o.csv").string()});
  EXPECT_EQ(observe.exit_code, 2);
  EXPECT_EQ(testing::LineCount(observe.err), 1);
  EXPECT_THAT(observe.err, HasSubstr(copy + ": expected a channel map: pass --channels MAP"));
  EXPECT_THAT(observe.err, HasSubstr("drillkit map draft " + copy + " -o MAP"));
}

TEST(Inspect, MapThatDisagreesIsOneLineAndExitTwo) {
  const auto run =
      RunDrillkit({"inspect", SourcePath("samples/logs/actuator-steps.flac"), "--channels",
                   SourcePath("samples/logs/feed-steps-five-rocks.channels.json")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::LineCount(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr("sample_rate_hz: expected 1000"));
}

TEST(Inspect, ThirdPartyLasThroughAMap) {
  const testing::TempDir dir;
  const std::string map = dir.Write("las.channels.json", R"({
    "schema": "drillkit.channels/1",
    "channels": [{"column": "ILD", "quantity": "unused"}, {"column": "DT", "quantity": "torque", "unit": "ft_lbf"}]})");
  const std::string las = std::string(DRILLKIT_SHARED_DIR) +
                          "/data/public/lasio-las/standards_examples/2.0_sample_2.0.las";
  const auto run = RunDrillkit({"inspect", las, "--channels", map});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("LAS 2.0"));
  EXPECT_THAT(run.out, HasSubstr("index:    depth, 3 rows"));
  EXPECT_THAT(run.out, HasSubstr("123.45"));
}

}  // namespace
}  // namespace drillkit::cli

namespace drillkit::cli {
namespace {

// docs/filters.md: the depth filter's fir1(32, 0.1) reading at 10 Hz and the literal 0.1 Hz.
TEST(FilterInfo, DepthFilterReadings) {
  const auto preset = RunDrillkit({"filter-info", "--preset", "depth"});
  ASSERT_EQ(preset.exit_code, 0) << preset.err;
  EXPECT_THAT(preset.out, HasSubstr("-6 dB at     0.502"));
  EXPECT_THAT(preset.out, HasSubstr("group delay  16.000 samples (1.6000 s)"));
  const auto literal =
      RunDrillkit({"filter-info", "--order", "32", "--cutoff-hz", "0.1", "--rate-hz", "10"});
  ASSERT_EQ(literal.exit_code, 0);
  EXPECT_THAT(literal.out, HasSubstr("-6 dB at     0.287"));
}

TEST(FilterInfo, CutoffAtNyquistIsOneLineAndExitTwo) {
  const auto run = RunDrillkit({"filter-info", "--kind", "butterworth", "--order", "2",
                                "--cutoff-hz", "5", "--rate-hz", "10"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::LineCount(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr("must lie between 0 and the Nyquist frequency"));
}

}  // namespace
}  // namespace drillkit::cli

namespace drillkit::cli {
namespace {

TEST(Derive, WritesTheTenHertzSeries) {
  const testing::TempDir dir;
  const std::string csv = (dir.path() / "series.csv").string();
  const auto run =
      RunDrillkit({"derive", SourcePath("samples/logs/speed-steps-five-rocks.flac"), "--model",
                   SourcePath("samples/models/delta-mine-1990.json"), "-o", csv});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("rows at 10 Hz"));
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_THAT(
      header,
      ::testing::StartsWith(
          "time_s,depth_ft,feed_psi,rpm,rot_psi,dist_psi,rate_ft_per_hr,rn_in_per_rev,on_bottom"));
  // Every other channel of the field layout names its unit.
  EXPECT_THAT(header, ::testing::EndsWith(",head_position_ft,rotary_speed_setpoint_rpm,"
                                          "vibration_axial_rms_g,vibration_transverse_rms_g,"
                                          "bailing_air_pressure_psi"));
}

TEST(Derive, MissingChannelIsOneLineExitTwoAndNothingWritten) {
  const testing::TempDir dir;
  const std::string map = dir.Write("m.json", R"({"schema": "drillkit.channels/1", "channels": [
      {"index": 0, "quantity": "feed_pressure"}, {"index": 2, "quantity": "rotary_speed"}]})");
  const std::string csv = (dir.path() / "series.csv").string();
  const auto run = RunDrillkit(
      {"derive", SourcePath("samples/logs/actuator-steps.flac"), "--channels", map, "-o", csv});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::LineCount(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr("m.json: channels: expected a rotation_pressure channel"));
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"m.json"});
}

// A log whose head position gives no depth anywhere (no readings at all: NaN, or empty
// cells) has no penetration rate to derive: one line, exit 2. (A head standing still the
// whole log is a valid depth: a stalled bit.)
TEST(Derive, NoValidDepthIsOneLineExitTwoAndNothingWritten) {
  for (const std::string head : {"NaN", ""}) {
    SCOPED_TRACE(head);
    const testing::TempDir dir;
    std::string text = "time_s,feed,rpm,rot,head\n";
    for (int k = 0; k < 600; ++k) {
      text += std::to_string(0.1 * k) + "," + std::to_string(1000 + k % 7) + "," +
              std::to_string(60 + k % 3) + "," + std::to_string(1500 + k % 5) + "," + head + "\n";
    }
    const std::string log = dir.Write("log.csv", text);
    dir.Write("log.channels.json", R"({"schema": "drillkit.channels/1", "sample_rate_hz": 10,
        "csv": {"index_column": "time_s", "index": "seconds"},
        "channels": [{"column": "feed", "quantity": "feed_pressure", "unit": "psi"},
                     {"column": "rpm", "quantity": "rotary_speed", "unit": "rpm"},
                     {"column": "rot", "quantity": "rotation_pressure", "unit": "psi"},
                     {"column": "head", "quantity": "head_position", "unit": "ft"}]})");
    const std::string csv = (dir.path() / "series.csv").string();
    const auto run = RunDrillkit({"derive", log, "-o", csv});
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(testing::LineCount(run.err), 1) << run.err;
    EXPECT_THAT(
        run.err,
        HasSubstr("log.csv: head_position: expected a head_position that gives a hole depth"));
    EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"log.channels.json", "log.csv"}));
  }
}

}  // namespace
}  // namespace drillkit::cli

namespace drillkit::cli {
namespace {

TEST(Observe, OneRowPerStateOfEveryLog) {
  const testing::TempDir dir;
  const std::string csv = (dir.path() / "obs.csv").string();
  const auto run = RunDrillkit({"observe", SourcePath("samples/logs/feed-steps-five-rocks.flac"),
                                SourcePath("samples/logs/speed-steps-five-rocks.flac"), "--strata",
                                SourcePath("samples/strata/synthetic-test-bench.json"), "-o", csv});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("feed-steps-five-rocks.flac: 45 states"));
  EXPECT_THAT(run.out, HasSubstr("speed-steps-five-rocks.flac: 30 states"));
  std::ifstream in(csv);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 1 + 45 + 30);
}

// Without --model the friction line comes from the actuator log's 7 rotary steps in air
// (the model's is 325 + 1.8443 N psi), and P_dist fills the feed log's observations.
TEST(Observe, FrictionLineFittedFromStatesInAir) {
  const testing::TempDir dir;
  const std::string csv = (dir.path() / "obs.csv").string();
  const auto run = RunDrillkit({"observe", SourcePath("samples/logs/actuator-steps.flac"),
                                SourcePath("samples/logs/feed-steps-five-rocks.flac"), "--strata",
                                SourcePath("samples/strata/synthetic-test-bench.json"), "-o", csv});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Friction line fitted to 7 states with the bit turning in air"));
  std::ifstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_THAT(
      header,
      HasSubstr(",feed_psi,feed_sd_psi,rpm,rpm_sd,rpm_setpoint,rot_psi,rot_sd_psi,dist_psi,"));
  EXPECT_THAT(first, Not(HasSubstr(",,,")));  // dist_psi and its sd are filled
}

// Depth intervals of a time log and of a depth-indexed log; a table cannot mix a feed
// pressure log with a weight-on-bit log.
TEST(Observe, ByDepthAndDepthIndexedLogs) {
  const testing::TempDir dir;
  const std::string csv = (dir.path() / "obs.csv").string();
  const std::string strata = SourcePath("samples/strata/synthetic-test-bench.json");
  auto run = RunDrillkit({"observe", SourcePath("samples/logs/feed-steps-five-rocks.flac"), "--by",
                          "depth", "--interval-ft", "5", "--strata", strata, "-o", csv});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // 1.0 to 105.2 ft drilled: intervals of 5 ft from 0 to 105 ft.
  EXPECT_THAT(
      run.out,
      HasSubstr("22 depth intervals of 5 ft (on-bottom samples, depth from the head position"));
  std::ifstream rows(csv);
  const std::string text{std::istreambuf_iterator<char>(rows), {}};
  EXPECT_EQ(testing::LineCount(text), 1 + 22);

  const std::string volve =
      std::string(DRILLKIT_SHARED_DIR) + "/data/public/volve-usrop/USROP_A1_F-7_depth.csv";
  const std::string map = SourcePath("tests/acquisition/maps/equinor-depth-log.channels.json");
  run = RunDrillkit(
      {"observe", volve, "--channels", map, "--interval-ft", "50", "--strata", strata, "-o", csv});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("depth intervals of 50 ft (a depth-indexed log)"));
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_THAT(header, HasSubstr(",wob_klbf,wob_sd_klbf,rpm,rpm_sd,rpm_setpoint,torque_ft_lbf,"));

  const std::string mixed = (dir.path() / "mixed.csv").string();
  run = RunDrillkit({"observe", SourcePath("samples/logs/feed-steps-five-rocks.flac"), volve,
                     "--by", "depth", "--strata", strata, "-o", mixed});
  EXPECT_EQ(run.exit_code, 2);
}

// What a reader took in a way the user should know reaches observe's output, not only
// inspect's: a LAS file whose rows hold one value more than ~C lists curves. The map is the
// unedited draft, and the file's own depth index decides that it is observed by depth (the
// draft's csv section, which a LAS file does not use, once made observe take it for a time
// log).
TEST(Observe, ReaderWarningsArePrinted) {
  const testing::TempDir dir;
  std::string las =
      "~V\nVERS. 2.0 :\nWRAP. NO :\n~W\nNULL. -999.25 :\n~C\nDEPT.FT :\nWOB.KLBF :\n"
      "RPM.RPM :\nROP.FT/HR :\n~A\n";
  for (int k = 0; k < 40; ++k) {
    las += std::to_string(100 + 0.5 * k) + " " + std::to_string(20 + k % 5) + " 120 " +
           std::to_string(50 + k % 7) + " 7\n";
  }
  const std::string log = dir.Write("well.las", las);
  const std::string map = (dir.path() / "well.channels.json").string();
  ASSERT_EQ(RunDrillkit({"map", "draft", log, "-o", map}).exit_code, 0);
  const std::string strata = dir.Write(
      "s.json", R"({"schema": "drillkit.strata/1", "layers": [{"top_ft": 0, "bottom_ft": 500,
      "rock": "unit"}]})");
  const auto run = RunDrillkit({"observe", log, "--channels", map, "--strata", strata, "--interval",
                                "5", "-o", (dir.path() / "obs.csv").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("well.las: warning: the data rows hold 5 values (line 12) but "
                                 "~C lists 4 curves: the last 1 of each row are ignored"));
  EXPECT_THAT(run.out, HasSubstr("4 depth intervals of 5 ft (a depth-indexed log)"));
}

TEST(Observe, BadOptionsExitTwoAndNothingWritten) {
  const testing::TempDir dir;
  const std::string csv = (dir.path() / "obs.csv").string();
  const std::string log = SourcePath("samples/logs/feed-steps-five-rocks.flac");
  const std::string strata = SourcePath("samples/strata/synthetic-test-bench.json");
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--by", "hole"}, {"--by", "depth", "--interval-ft", "0"}}) {
    std::vector<std::string> args = {"observe", log, "--strata", strata, "-o", csv};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto run = RunDrillkit(args);
    EXPECT_EQ(run.exit_code, 2) << bad[1];
    EXPECT_EQ(testing::LineCount(run.err), 1) << run.err;
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(Observe, BadStrataIsOneLineExitTwoAndNothingWritten) {
  const testing::TempDir dir;
  const std::string strata =
      dir.Write("s.json", R"({"schema": "drillkit.strata/2", "layers": []})");
  const std::string csv = (dir.path() / "obs.csv").string();
  const auto run = RunDrillkit({"observe", SourcePath("samples/logs/feed-steps-five-rocks.flac"),
                                "--strata", strata, "-o", csv});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::LineCount(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr("unsupported major version 2"));
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"s.json"});
}

}  // namespace
}  // namespace drillkit::cli

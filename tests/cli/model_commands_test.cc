#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/json_reader.h"
#include "core/simd.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::LineCount;
using testing::RunDrillkit;
using testing::SourcePath;

const std::string kModel = SourcePath("samples/models/delta-mine-1990.json");

TEST(Cli, VersionAndHelp) {
  const auto version = RunDrillkit({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_THAT(version.out, HasSubstr("drillkit 0."));
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"},
                                               {"model", "--help"},
                                               {"model", "check", "--help"},
                                               {"strata", "check", "--help"}}) {
    const auto help = RunDrillkit(args);
    EXPECT_EQ(help.exit_code, 0) << args.back();
    EXPECT_THAT(help.out, HasSubstr("Usage"));
  }
}

// --version names the vector kernels in use: the widest this CPU runs, or DRILLKIT_SIMD's; a
// target that is unknown (or that the CPU lacks) is one line naming the variable, exit 2.
TEST(Cli, VersionNamesTheVectorKernels) {
  std::string widest;
  for (const SimdTarget target : SupportedSimdTargets()) widest = SimdTargetName(target);
  EXPECT_THAT(RunDrillkit({"--version"}).out, HasSubstr("vector kernels: " + widest + " ("));
  setenv("DRILLKIT_SIMD", "baseline", 1);
  const auto baseline = RunDrillkit({"--version"});
  setenv("DRILLKIT_SIMD", "avx9", 1);
  const auto unknown = RunDrillkit({"--version"});
  unsetenv("DRILLKIT_SIMD");
  EXPECT_EQ(baseline.exit_code, 0);
  EXPECT_THAT(baseline.out, HasSubstr("vector kernels: baseline ("));
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("drillkit: DRILLKIT_SIMD: avx9: expected a vector target "
                                     "this CPU runs: baseline"));
  EXPECT_EQ(LineCount(unknown.err), 1);
}

TEST(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(RunDrillkit({}).exit_code, 2);
  EXPECT_EQ(RunDrillkit({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(RunDrillkit({"model", "check"}).exit_code, 2);
}

TEST(Cli, ModelCheckPrintsTheThesisTables) {
  const auto run = RunDrillkit({"model", "check", kModel});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  // Rows as table 5.1 prints them.
  EXPECT_THAT(run.out, HasSubstr("Bankston Fork Limestone"));
  EXPECT_THAT(run.out, HasSubstr("R = 0.001178 W^0.9 N^1.085"));
  EXPECT_THAT(run.out, HasSubstr("R = 0.49012 W^0.4889 N^0.6191"));
  EXPECT_THAT(run.out, HasSubstr("36.67"));
  // Table 5.4 and 5.3.
  EXPECT_THAT(run.out, HasSubstr("P_dist = 16.418 W^0.645"));
  EXPECT_THAT(run.out, HasSubstr("P_dist = [0.9837 + 0.4108 sqrt(R/N)] W"));
  EXPECT_THAT(run.out, HasSubstr("P_dist = [3.3326 - 2.5254 sqrt(R/N)] W"));
  EXPECT_THAT(run.out, HasSubstr("P_rot = 325 + 1.8443 N"));
  EXPECT_THAT(run.out, HasSubstr("wn 4.7 rad/s, zeta 0.65, delay 0.2 s"));
}

TEST(Cli, ModelCheckTable52BuryingFeedMatchesTheThesis) {
  // Table 5.2: the inserts (0.5 in) are buried above about 1200 psi in the shales and Anvil
  // Rock Sandstone at every speed up to 120 rev/min. Our column solves R/N = 0.5 at 120
  // rev/min exactly; those three must come out between 1000 and 1400 psi.
  const auto run = RunDrillkit({"model", "check", kModel});
  ASSERT_EQ(run.exit_code, 0);
  for (const std::string rock : {"Anvil Rock Sandstone", "Lawson Shale", "Sandy Shale"}) {
    const auto row = run.out.find(rock + "  ", run.out.find("table 5.2"));
    ASSERT_NE(row, std::string::npos) << rock;
    const auto psi = run.out.rfind(" psi", run.out.find('\n', row));
    const auto start = run.out.rfind(' ', psi - 1) + 1;
    const double feed_psi = std::stod(run.out.substr(start, psi - start));
    EXPECT_GT(feed_psi, 1000.0) << rock;
    EXPECT_LT(feed_psi, 1400.0) << rock;
  }
}

TEST(Cli, StrataCheckPrintsLayers) {
  const auto run =
      RunDrillkit({"strata", "check", SourcePath("samples/strata/chapter8-five-layers.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("4.00      5.00         1.00            brereton_limestone"));
}

TEST(Cli, BadModelIsOneLineAndExitTwo) {
  const testing::TempDir dir;
  auto doc = ReadJsonFile(kModel);
  doc["actuators"]["rotary"]["zeta"] = 7;
  const std::string path = dir.Write("bad.json", doc.dump());
  const auto run = RunDrillkit({"model", "check", path});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(LineCount(run.err), 1);
  EXPECT_EQ(run.err,
            "drillkit: " + path + ": actuators.rotary.zeta: expected a number in (0, 5], got 7\n");
}

TEST(Cli, NotJsonStrataIsOneLineAndExitTwo) {
  const testing::TempDir dir;
  const std::string path = dir.Write("bad.json", "layers: 1\n");
  const auto run = RunDrillkit({"strata", "check", path});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(LineCount(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr(path + ": line 1, column 1: expected valid JSON"));
}

TEST(Cli, OverlappingStrataIsOneLineAndExitTwo) {
  const testing::TempDir dir;
  const std::string path = dir.Write(
      "s.json",
      R"({"schema": "drillkit.strata/1", "layers": [{"top_ft": 0, "bottom_ft": 2, "rock": "a"},
          {"top_ft": 1, "bottom_ft": 3, "rock": "b"}]})");
  const auto run = RunDrillkit({"strata", "check", path});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(LineCount(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr(path + ": layers[1]: overlaps the previous layer"));
}

}  // namespace
}  // namespace drillkit::cli

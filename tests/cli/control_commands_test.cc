#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/json_reader.h"
#include "sim/scenario_file.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::LineCount;
using testing::RunDrillkit;
using testing::SourcePath;

const std::string kModel = SourcePath("samples/models/delta-mine-1990.json");
const std::string kFig84 = SourcePath("samples/scenarios/fig8-4.json");

TEST(Margins, PrintsTheTableAndWritesTheCsvAndHeatMap) {
  const testing::TempDir dir;
  const auto csv = dir.path() / "m.csv";
  const auto svg = dir.path() / "m.svg";
  const auto run = RunDrillkit({"margins", "--model", kModel, "--scenario", kFig84, "--rpm",
                                "30,130", "-o", csv.string(), "--plot", svg.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Stability margins of scenario fig8-4 (thesis controller)"));
  EXPECT_THAT(run.out, HasSubstr("unstable"));
  EXPECT_THAT(run.out, HasSubstr("open (feed at its limit)"));  // Bankston Fork at 30
  // Header and five rocks at two speeds.
  EXPECT_EQ(LineCount(testing::ReadText(csv)), 11);
  EXPECT_THAT(testing::ReadText(csv), HasSubstr("sandy_shale,30,rn,"));
  EXPECT_THAT(testing::ReadText(svg), HasSubstr("<svg"));
  EXPECT_THAT(testing::ReadText(svg), HasSubstr("Sandy Shale"));
}

TEST(Margins, BadInputIsOneLineExitTwoAndNothingWritten) {
  const testing::TempDir dir;
  const auto csv = (dir.path() / "m.csv").string();
  const auto negative = RunDrillkit(
      {"margins", "--model", kModel, "--scenario", kFig84, "--rpm", "30,-5", "-o", csv});
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_EQ(LineCount(negative.err), 1) << negative.err;
  const std::string bad = dir.Write("bad.json", R"({"schema": "drillkit.scenario/1"})");
  const auto missing = RunDrillkit({"margins", "--model", kModel, "--scenario", bad, "-o", csv});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(LineCount(missing.err), 1) << missing.err;
  EXPECT_THAT(missing.err, HasSubstr("bad.json"));
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"bad.json"}));
}

// Evaluating given gains on two scenarios of the grid; the tuned scenario written loads and
// carries the kind and gains.
TEST(Tune, EvaluatesGainsAndWritesTheScenario) {
  const testing::TempDir dir;
  const auto out = dir.path() / "tuned.json";
  const auto report = dir.path() / "costs.csv";
  const auto run = RunDrillkit(
      {"tune", "--model", kModel, "--scenarios",
       SourcePath("samples/scenarios/robust/sandy_shale-30.json"),
       SourcePath("samples/scenarios/robust/lawson_shale-to-brereton_limestone-75.json"), "--gains",
       "1705.8,536.6,323.1", "--template", SourcePath("samples/scenarios/fig8-3.json"), "-o",
       out.string(), "--report", report.string(), "--threads", "2"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Evaluated the scheduled controller on 2 scenarios"));
  EXPECT_THAT(run.out, HasSubstr("met in 2 of 2 scenarios"));
  EXPECT_THAT(run.out, HasSubstr("Smallest margins: gain "));
  EXPECT_EQ(LineCount(testing::ReadText(report)), 3);
  const sim::Scenario tuned = sim::ReadScenarioFile(out.string());
  EXPECT_EQ(tuned.controller.kind, sim::ControllerKind::kScheduled);
  EXPECT_DOUBLE_EQ(tuned.controller.rn_loop.kp, 1705.8);
  EXPECT_DOUBLE_EQ(tuned.controller.rn_loop.kv, 323.1);
  EXPECT_EQ(tuned.strata.layers().size(), 5u);  // the strata path still resolves
}

TEST(Tune, SearchesOnAScenarioDirectory) {
  const testing::TempDir dir;
  std::ifstream in(SourcePath("samples/scenarios/robust/sandy_shale-30.json"));
  std::stringstream text;
  text << in.rdbuf();
  dir.Write("a.json", text.str());
  const auto run =
      RunDrillkit({"tune", "--model", kModel, "--scenarios", dir.path().string(), "--refine", "4"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(
      run.out,
      HasSubstr("Tuned the scheduled controller on 1 scenarios: 52 evaluations, 52 simulations"));
}

TEST(Tune, BadInputIsOneLineExitTwoAndNothingWritten) {
  const testing::TempDir dir;
  const auto out = (dir.path() / "tuned.json").string();
  const std::string grid = SourcePath("samples/scenarios/robust/sandy_shale-30.json");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--gains", "1,2"}, std::vector<std::string>{"--gains", "1,-2,3"},
        std::vector<std::string>{"--kind", "fuzzy"}, std::vector<std::string>{"--threads", "0"}}) {
    std::vector<std::string> command = {"tune", "--model", kModel, "--scenarios", grid, "-o", out};
    command.insert(command.end(), args.begin(), args.end());
    const auto run = RunDrillkit(command);
    EXPECT_EQ(run.exit_code, 2) << args[0];
    EXPECT_EQ(LineCount(run.err), 1) << run.err;
  }
  const auto empty = dir.path() / "empty";
  std::filesystem::create_directory(empty);
  const auto none =
      RunDrillkit({"tune", "--model", kModel, "--scenarios", empty.string(), "-o", out});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("empty: directory: expected scenario files (*.json)"));
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"empty"}));
}

}  // namespace
}  // namespace drillkit::cli

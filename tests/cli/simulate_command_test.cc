#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/json_reader.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::LineCount;
using testing::RunDrillkit;
using testing::SourcePath;

const std::string kModel = SourcePath("samples/models/delta-mine-1990.json");
const std::string kFig83 = SourcePath("samples/scenarios/fig8-3.json");

TEST(Simulate, WritesTheSeriesThePlotAndTheSummary) {
  const testing::TempDir dir;
  const std::string csv = (dir.path() / "run.csv").string();
  const std::string svg = (dir.path() / "run.svg").string();
  const auto run =
      RunDrillkit({"simulate", "--model", kModel, "--scenario", kFig83, "-o", csv, "--plot", svg});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Scenario fig8-3: reached 5.00 ft"));
  EXPECT_THAT(run.out, HasSubstr("regulate P_rot"));
  EXPECT_THAT(run.out, HasSubstr("sandy_shale"));
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "time_s,depth_ft,rock,rpm_setpoint,rpm,feed_demand_psi,feed_psi,rot_psi,dist_psi,"
            "rate_ft_per_hr,rn_in_per_rev,mode");
  std::string row;
  int rows = 0;
  std::string last;
  while (std::getline(in, row)) {
    ++rows;
    last = row;
  }
  EXPECT_GT(rows, 500);  // 10 Hz over more than 50 s
  EXPECT_THAT(last, HasSubstr(",brereton_limestone,"));
  EXPECT_THAT(last, HasSubstr(",prot"));
  std::ifstream plot(svg);
  std::stringstream text;
  text << plot.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("<svg"));
  EXPECT_THAT(text.str(), HasSubstr("Sandy Shale"));
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"run.csv", "run.svg"}));
}

// Bad input: one line on stderr, exit 2, and nothing written where the outputs would go.
class SimulateBadInput : public ::testing::Test {
 protected:
  void ExpectRejected(const nlohmann::json& scenario, const std::string& expected) {
    const std::string path = dir_.Write("bad.json", scenario.dump());
    const std::string csv = (dir_.path() / "run.csv").string();
    const std::string png = (dir_.path() / "run.png").string();
    const auto run =
        RunDrillkit({"simulate", "--model", kModel, "--scenario", path, "-o", csv, "--plot", png});
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(LineCount(run.err), 1) << run.err;
    EXPECT_THAT(run.err, HasSubstr(path + ": "));
    EXPECT_THAT(run.err, HasSubstr(expected));
    EXPECT_EQ(dir_.Entries(), std::vector<std::string>{"bad.json"});
  }
  nlohmann::json Fig83() const {
    auto doc = ReadJsonFile(kFig83);
    doc["strata"] = SourcePath("samples/strata/chapter8-five-layers.json");
    return doc;
  }
  testing::TempDir dir_;
};

TEST_F(SimulateBadInput, UnknownRock) {
  auto doc = Fig83();
  doc["strata"] = {{"schema", "drillkit.strata/1"},
                   {"layers", {{{"top_ft", 0}, {"bottom_ft", 5}, {"rock", "granite"}}}}};
  ExpectRejected(doc, "unknown rock id \"granite\"");
}

TEST_F(SimulateBadInput, OverlappingStrata) {
  auto doc = Fig83();
  doc["strata"] = {{"schema", "drillkit.strata/1"},
                   {"layers",
                    {{{"top_ft", 0}, {"bottom_ft", 2}, {"rock", "sandy_shale"}},
                     {{"top_ft", 1}, {"bottom_ft", 5}, {"rock", "lawson_shale"}}}}};
  ExpectRejected(doc, "overlaps the previous layer");
}

TEST_F(SimulateBadInput, StopAboveStart) {
  auto doc = Fig83();
  doc["start_depth_ft"] = 3.0;
  doc["stop"]["depth_ft"] = 2.0;
  ExpectRejected(doc, "stop.depth_ft: expected a stop depth below the start depth");
}

TEST_F(SimulateBadInput, NegativeGain) {
  auto doc = Fig83();
  doc["controller"]["rn_loop"]["kp"] = -1;
  ExpectRejected(doc, "controller.rn_loop.kp: expected a number from 0 to 1e+09");
}

TEST_F(SimulateBadInput, StepNotDividingThePeriod) {
  auto doc = Fig83();
  doc["plant"]["step_s"] = 0.0007;
  ExpectRejected(doc, "does not divide the controller period");
}

TEST_F(SimulateBadInput, PlotNameWithoutKnownExtension) {
  const std::string csv = (dir_.path() / "run.csv").string();
  const auto run = RunDrillkit({"simulate", "--model", kModel, "--scenario", kFig83, "-o", csv,
                                "--plot", (dir_.path() / "run.pdf").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("expected a plot file ending in .svg or .png"));
  EXPECT_TRUE(dir_.Entries().empty());
}

}  // namespace
}  // namespace drillkit::cli

// drillkit track as a user runs it after drillkit batch: a bit whose K the synth made fall
// from a known hole on, the alarm after that hole and never before, and the refusals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/json_reader.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;
using testing::SourcePath;

const std::string kModel = "samples/models/delta-mine-1990.json";

// Ten production holes of one rig and bit through two layers: K as the model's for holes 1-5,
// then 5 % less a hole (the synth's --k-scale). The estimates scatter about 0.5 % from hole to
// hole here, so with the default 2 % hole spread the CUSUM (k 0.75, h 6) crosses within
// three worn holes, and never before the wear.
class TrackFleet : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.Write("strata.json", R"({"schema": "drillkit.strata/1", "layers": [)"
                              R"({"top_ft": 0, "bottom_ft": 4, "rock": "lawson_shale"},)"
                              R"({"top_ft": 4, "bottom_ft": 9, "rock": "anvil_rock_sandstone"}]})");
    dir_.Write("drill.json",
               R"({"schema": "drillkit.protocol/1", "sample_rate_hz": 100, "start_depth_ft": 1,)"
               R"( "drilling": {"feed_psi": 1200, "rpm": 80}, "tests": [], "end_depth_ft": 8})");
    std::string holes;
    for (int h = 1; h <= 10; ++h) {
      const std::string name = "h" + std::to_string(h) + ".flac";
      const double scale = h <= 5 ? 1.0 : std::pow(0.95, h - 5);
      const auto synth =
          RunDrillkit({"synth", "--model", SourcePath(kModel), "--strata", Path("strata.json"),
                       "--protocol", Path("drill.json"), "--seed", std::to_string(h), "--k-scale",
                       std::to_string(scale), "-o", Path(name)});
      ASSERT_EQ(synth.exit_code, 0) << synth.err;
      holes += std::string(h > 1 ? "," : "") + R"({"log": ")" + name +
               R"(", "rig": "D75K-1", "bit": "Q2J-7"})";
    }
    dir_.Write("fleet.batch.json",
               R"({"schema": "drillkit.batch/1", "output_dir": "out", "run": ["observe"],)"
               R"( "observe_by": "depth", "strata": "strata.json", "holes": [)" +
                   holes + "]}");
    const auto batch = RunDrillkit(
        {"batch", Path("fleet.batch.json"), "--jobs", "2", "--store", Path("fleet.sqlite")});
    ASSERT_EQ(batch.exit_code, 0) << batch.err;
  }
  std::string Path(const std::string& name) const { return (dir_.path() / name).string(); }
  testing::TempDir dir_;
};

TEST_F(TrackFleet, AlarmsWithinThreeWornHolesAndNeverBefore) {
  const auto run =
      RunDrillkit({"track", Path("fleet.batch.json"), "--model", SourcePath(kModel), "-o",
                   Path("track.json"), "--table", Path("track.csv"), "--plot-dir", Path("plots")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json track = ReadJsonFile(Path("track.json"));
  ASSERT_EQ(track["bits"].size(), 1u);
  EXPECT_EQ(track["bits"][0]["rig"], "D75K-1");
  ASSERT_EQ(track["bits"][0]["rocks"].size(), 2u);
  for (const auto& rock : track["bits"][0]["rocks"]) {
    SCOPED_TRACE(rock["rock"].get<std::string>());
    ASSERT_EQ(rock["holes"].size(), 10u);
    ASSERT_FALSE(rock["alarms"].empty());
    const std::string first = rock["alarms"][0];
    EXPECT_THAT((std::vector<std::string>{"h6", "h7", "h8"}), ::testing::Contains(first));
    // Unworn holes: each estimate within 2 % of the model's K (smearing and the start of the
    // hole aside, the synth drills the model's laws exactly).
    const double k = ReadJsonFile(
        SourcePath(kModel))["rocks"][rock["rock"].get<std::string>()]["penetration_rate"]["K"];
    EXPECT_NEAR(std::exp(rock["holes"][0]["ln_k"].get<double>()), k, 0.02 * k);
  }
  EXPECT_TRUE(std::filesystem::exists(Path("plots/D75K-1_Q2J-7_lawson_shale.svg")));
  EXPECT_THAT(run.out, HasSubstr("WEAR ALARM at h"));
}

// The same track from the store batch filled as from its folders, and into the store.
TEST_F(TrackFleet, FromTheStoreIsTheTrackFromTheFoldersAndItsAlarmsAreQueried) {
  const auto folders = RunDrillkit({"track", Path("fleet.batch.json"), "--model",
                                    SourcePath(kModel), "-o", Path("folders.json")});
  ASSERT_EQ(folders.exit_code, 0) << folders.err;
  const auto stored = RunDrillkit({"track", "--store", Path("fleet.sqlite"), "--model",
                                   SourcePath(kModel), "-o", Path("stored.json")});
  ASSERT_EQ(stored.exit_code, 0) << stored.err;
  EXPECT_EQ(ReadJsonFile(Path("stored.json")), ReadJsonFile(Path("folders.json")));
  EXPECT_THAT(stored.out, HasSubstr("and the track into "));
  const nlohmann::json track = ReadJsonFile(Path("stored.json"));
  std::string alarms;
  for (const auto& rock : track["bits"][0]["rocks"]) {
    for (const auto& hole : rock["alarms"]) {
      alarms += rock["rock"].get<std::string>() + "|" + hole.get<std::string>() + "\n";
    }
  }
  ASSERT_FALSE(alarms.empty());
  const auto query = testing::RunProgram(
      "sqlite3", {Path("fleet.sqlite"), "SELECT rock, hole FROM wear_alarms ORDER BY rock, place"});
  EXPECT_EQ(query.out, alarms);
}

TEST_F(TrackFleet, AHoleWithoutObservationsIsNamedAndTheExitSaysPartial) {
  std::filesystem::remove(Path("out/h3/observations.csv"));
  const auto run = RunDrillkit(
      {"track", Path("fleet.batch.json"), "--model", SourcePath(kModel), "-o", Path("track.json")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_THAT(run.out, HasSubstr("Skipped hole h3: no "));
  EXPECT_THAT(run.out, HasSubstr("(its observe step has not run, or failed)"));
  EXPECT_EQ(ReadJsonFile(Path("track.json"))["bits"][0]["holes"].size(), 9u);
  const auto csv = RunDrillkit(
      {"track", Path("holes.csv"), "--model", SourcePath(kModel), "-o", Path("other.json")});
  EXPECT_EQ(csv.exit_code, 2);
  EXPECT_THAT(csv.err, HasSubstr("holes.csv: expected a drillkit.batch/1 manifest (JSON)"));
  EXPECT_FALSE(std::filesystem::exists(Path("other.json")));
  dir_.Write("bad.batch.json",
             R"({"schema": "drillkit.batch/1", "output_dir": "out", "run": ["observe"],)"
             R"( "interval_ft": 2, "strata": "strata.json", "holes": [{"log": "h1.flac"}]})");
  const auto bad = RunDrillkit({"batch", Path("bad.batch.json")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err,
              HasSubstr("interval_ft: expected \"observe_by\": \"depth\" with an interval"));
}

}  // namespace
}  // namespace drillkit::cli

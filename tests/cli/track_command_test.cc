// drillkit track as a user runs it after drillkit batch: a bit whose K the synth made fall
// from a known hole on, the alarm after that hole and never before, and the refusals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/json_reader.h"
#include "regression/observation_table.h"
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
               R"(", "rig": "D75K-1", "bit": "Q2J-7", "bench": "1040", "collar_east_ft": )" +
               std::to_string(20 * h) + R"(, "collar_north_ft": )" + std::to_string(15 * (h % 3)) +
               "}";
    }
    dir_.Write("fleet.batch.json",
               R"({"schema": "drillkit.batch/1", "output_dir": "out", "run": ["observe",)"
               R"( "recognize"], "observe_by": "depth", "strata": "strata.json", "model": ")" +
                   SourcePath(kModel) + R"(", "holes": [)" + holes + "]}");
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

// The bench's map: each hole at its collar with the rock recognised over most of its depth
// (anvil rock, 4 of the 7 ft drilled) and its drillability, the depth-weighted mean of
// (R/5N)/(W/1000) over its observations with W, N and R positive, which falls with the bit's wear.
// The worn holes' Lawson Shale, its K down by a quarter and more against the unworn model's,
// is recognised as anvil rock too: the rock map of a worn bit says so, as it should.
TEST_F(TrackFleet, MapsTheBenchByEachHolesRecognisedRockAndDrillability) {
  const auto run =
      RunDrillkit({"track", "--store", Path("fleet.sqlite"), "--model", SourcePath(kModel), "-o",
                   Path("track.json"), "--plot-dir", Path("plots")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("(2 tracks, 2 bench maps)"));
  for (const char* map : {"plots/bench-1040.rock.svg", "plots/bench-1040.drillability.svg"}) {
    EXPECT_THAT(testing::ReadText(Path(map)), HasSubstr("<svg")) << map;
  }
  const nlohmann::json track = ReadJsonFile(Path("track.json"));
  ASSERT_EQ(track["benches"].size(), 1u);
  const nlohmann::json& holes = track["benches"][0]["holes"];
  ASSERT_EQ(holes.size(), 10u);
  for (std::size_t h = 0; h < holes.size(); ++h) {
    SCOPED_TRACE(h);
    EXPECT_EQ(holes[h]["collar_east_ft"], 20.0 * static_cast<double>(h + 1));
    EXPECT_EQ(holes[h]["rock"], "anvil_rock_sandstone");
    if (h < 5) {
      EXPECT_NEAR(holes[h]["rock_share"].get<double>(), 4.0 / 7.0, 0.02);
    }
    const regression::ObservationTable table = regression::ReadObservationsCsv(
        Path("out/h" + std::to_string(h + 1) + "/observations.csv"));
    double sum = 0.0, span = 0.0;
    for (const regression::Observation& o : table.rows) {
      if (!(o.w > 0.0 && o.rpm > 0.0 && o.rate_ft_per_hr > 0.0)) continue;
      const double ft = o.depth_to_ft - o.depth_from_ft;
      sum += ft * (o.rate_ft_per_hr / (5.0 * o.rpm)) / (o.w / 1000.0);
      span += ft;
    }
    EXPECT_NEAR(holes[h]["drillability_in_per_rev_per_kpsi"].get<double>(), sum / span,
                1e-12 * sum / span);
  }
  // Five holes worn 5 % a hole: K, and so R at the same W and N, is 0.95^5 = 0.77 of new.
  EXPECT_LT(holes[9]["drillability_in_per_rev_per_kpsi"].get<double>(),
            0.85 * holes[0]["drillability_in_per_rev_per_kpsi"].get<double>());
  const auto query = testing::RunProgram(
      "sqlite3", {Path("fleet.sqlite"), "SELECT COUNT(*), MIN(rock), MAX(rock) FROM bench_map"});
  EXPECT_EQ(query.out, "10|anvil_rock_sandstone|anvil_rock_sandstone\n");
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

// Every hole cut to two observations, fewer than a rock needs: nothing is tracked, and the
// exit says so (3), each rock of each hole named.
TEST_F(TrackFleet, NoRockTrackedIsNoResult) {
  for (int h = 1; h <= 10; ++h) {
    const std::string path = Path("out/h" + std::to_string(h) + "/observations.csv");
    std::istringstream in(testing::ReadText(path));
    std::string kept, line;
    for (int n = 0; n < 3 && std::getline(in, line); ++n) kept += line + "\n";
    std::ofstream(path) << kept;
  }
  const auto run = RunDrillkit(
      {"track", Path("fleet.batch.json"), "--model", SourcePath(kModel), "-o", Path("none.json")});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_THAT(run.err, HasSubstr("no rock was tracked in any hole"));
  EXPECT_THAT(run.out, HasSubstr("fewer than 3 usable"));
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

// drillkit batch and merge on the sample logs: every hole run, a failing hole reported and
// skipped, a second run resumed (nothing redone), shards, and merged tables.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/json_reader.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;
using testing::SourcePath;

std::string Manifest(const testing::TempDir& dir, const std::string& run) {
  return dir.Write("manifest.json", R"({"schema": "drillkit.batch/1", "output_dir": "out",
      "run": )" + run + R"(, "model": ")" +
                                        SourcePath("samples/models/delta-mine-1990.json") +
                                        R"(", "strata": ")" +
                                        SourcePath("samples/strata/synthetic-test-bench.json") +
                                        R"(", "holes": [
        {"log": ")" + SourcePath("samples/logs/feed-steps-five-rocks.flac") +
                                        R"("},
        {"log": "missing.flac"},
        {"log": ")" + SourcePath("samples/logs/speed-steps-five-rocks.flac") +
                                        R"("}]})");
}

std::vector<nlohmann::json> Lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

TEST(Batch, RunsEveryHoleReportsTheFailingOneAndResumes) {
  const testing::TempDir dir;
  const std::string manifest = Manifest(dir, R"(["observe", "validate"])");
  auto run = RunDrillkit({"batch", manifest, "--jobs", "2"});
  EXPECT_EQ(run.exit_code, 3);  // one hole failed
  EXPECT_EQ(testing::LineCount(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("1 of 3 holes failed"));
  int ok = 0, failed = 0;
  for (const auto& line : Lines(run.out)) {
    if (!line.contains("status")) continue;
    ok += line["status"] == "ok";
    if (line["status"] == "failed") {
      ++failed;
      EXPECT_EQ(line["hole"], "missing");
      EXPECT_EQ(line["step"], "observe");  // validate not tried after it
    }
  }
  EXPECT_EQ(ok, 4);
  EXPECT_EQ(failed, 1);
  EXPECT_EQ(Lines(run.out).back()["holes"], 3);
  const auto out = dir.path() / "out";
  EXPECT_TRUE(std::filesystem::exists(out / "feed-steps-five-rocks" / "observations.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "speed-steps-five-rocks" /
                                      "speed-steps-five-rocks.validation.csv"));
  // Again: every step's record matches its inputs and outputs, so nothing is redone.
  run = RunDrillkit({"batch", manifest});
  int skipped = 0;
  for (const auto& line : Lines(run.out)) skipped += line.value("status", "") == "skipped";
  EXPECT_EQ(skipped, 4);
  // Merged: the two holes' tables, 45 + 30 states.
  const std::string merged = (dir.path() / "fleet.csv").string();
  run = RunDrillkit({"merge", (out / "feed-steps-five-rocks" / "observations.csv").string(),
                     (out / "speed-steps-five-rocks" / "observations.csv").string(), "-o", merged});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("75 observations from 2 tables"));
}

TEST(Batch, ShardsTakeEveryNthHole) {
  const testing::TempDir dir;
  const auto run = RunDrillkit({"batch", Manifest(dir, R"(["observe"])"), "--shard", "1/2"});
  EXPECT_EQ(run.exit_code, 3);  // the one hole of shard 1 is the missing one
  const auto lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["hole"], "missing");
  EXPECT_EQ(lines[1]["shard"], "1/2");
}

// A CSV manifest lists the holes; the steps and the rest come from the options.
TEST(Batch, CsvManifest) {
  const testing::TempDir dir;
  const std::string holes = dir.Write(
      "holes.csv", "log\n" + SourcePath("samples/logs/speed-steps-five-rocks.flac") + "\n");
  const auto run = RunDrillkit({"batch", holes, "--run", "observe,validate", "--model",
                                SourcePath("samples/models/delta-mine-1990.json"), "--strata",
                                SourcePath("samples/strata/synthetic-test-bench.json"),
                                "--output-dir", (dir.path() / "out").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1]["step"], "validate");
  EXPECT_EQ(lines[1]["status"], "ok");
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "speed-steps-five-rocks" /
                                      "speed-steps-five-rocks.validation.svg"));
  const auto bad = RunDrillkit(
      {"batch", holes, "--run", "observe,dance", "--output-dir", (dir.path() / "o2").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--run: dance: expected observe, fit, validate or recognize"));
}

// A hole's bench and collar, from a CSV manifest, as the store keeps them; one coordinate
// without the other, a coordinate that is not a number, and a row of seven cells refused.
TEST(Batch, BenchAndCollarOfEachHoleGoIntoTheStore) {
  const testing::TempDir dir;
  const std::string log = SourcePath("samples/logs/speed-steps-five-rocks.flac");
  const std::string holes =
      dir.Write("holes.csv", "log,channels,strata,rig,bit,bench,east,north\n" + log +
                                 ",,,D75K-1,Q2J-7,1040,2512.5,-310.25\n");
  const std::string store = (dir.path() / "fleet.sqlite").string();
  const auto run = RunDrillkit({"batch", holes, "--run", "observe", "--strata",
                                SourcePath("samples/strata/synthetic-test-bench.json"),
                                "--output-dir", (dir.path() / "out").string(), "--store", store});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("\"store\":\"" + store + "\""));
  const auto query = testing::RunProgram(
      "sqlite3", {store,
                  "SELECT rig, bit, bench, collar_east_ft, collar_north_ft, status, "
                  "w_quantity, (SELECT COUNT(*) FROM observations) FROM holes"});
  // Every row of the hole's observations.csv, its header aside.
  const int rows = testing::LineCount(testing::ReadText(
                       dir.path() / "out" / "speed-steps-five-rocks" / "observations.csv")) -
                   1;
  EXPECT_EQ(query.out,
            "D75K-1|Q2J-7|1040|2512.5|-310.25|ok|feed_pressure|" + std::to_string(rows) + "\n");

  const auto refused = [&](const std::string& name, const std::string& text) {
    const auto bad = RunDrillkit({"batch", dir.Write(name, text), "--run", "observe", "--strata",
                                  "s.json", "--output-dir", "o"});
    EXPECT_EQ(bad.exit_code, 2) << name;
    EXPECT_EQ(testing::LineCount(bad.err), 1) << bad.err;
    return bad.err;
  };
  EXPECT_THAT(refused("seven.csv", "log\na.flac,,,r,b,1040,12\n"),
              HasSubstr("seven.csv: line 2: expected log[,channels[,strata[,rig[,bit[,bench[,"
                        "collar_east_ft,collar_north_ft]]]]]], got 7 cells"));
  EXPECT_THAT(refused("word.csv", "log\na.flac,,,r,b,1040,12,north\n"),
              HasSubstr("word.csv: line 2: expected the collar's east and north in ft, two "
                        "numbers, got \"12\" and \"north\""));
  const auto half = RunDrillkit(
      {"batch", dir.Write("half.json", R"({"schema": "drillkit.batch/1", "output_dir": "o",)"
                                       R"( "run": ["observe"], "strata": "s.json", "holes":)"
                                       R"( [{"log": "a.flac", "collar_east_ft": 12}]})")});
  EXPECT_EQ(half.exit_code, 2);
  EXPECT_THAT(half.err, HasSubstr("half.json: holes[0]: expected collar_east_ft and "
                                  "collar_north_ft together"));
}

TEST(Batch, BadManifestOrShardIsOneLineExitTwo) {
  const testing::TempDir dir;
  const std::string bad = dir.Write("bad.json", R"({"schema": "drillkit.batch/1",
      "output_dir": "out", "run": ["observe", "dance"], "strata": "s.json",
      "holes": [{"log": "a.flac"}]})");
  auto run = RunDrillkit({"batch", bad});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::LineCount(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr("bad.json: run[1]: expected \"observe\""));
  run = RunDrillkit({"batch", Manifest(dir, R"(["observe"])"), "--shard", "2/2"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("--shard: 2/2: expected I/N, two whole numbers with 0 <= I < N"));
  const std::string wob = dir.Write("w.csv", "log,state,test,stepped\n");
  run = RunDrillkit({"merge", wob, "-o", (dir.path() / "m.csv").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "m.csv"));
}

}  // namespace
}  // namespace drillkit::cli

// batch resumes by content: after an output is truncated, deleted or corrupted, or a step's
// record is damaged, exactly the steps that wrote or read it run again; a failed step is
// never taken for done.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using testing::SourcePath;
namespace fs = std::filesystem;
using Json = nlohmann::json;

struct Rerun {
  int exit_code = 0;
  std::set<std::string> ran;  // the steps that ran (not skipped)
  std::set<std::string> failed;
};

Rerun RunBatch(const std::string& manifest) {
  const auto run = testing::RunDrillkit({"batch", manifest});
  Rerun r;
  r.exit_code = run.exit_code;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);) {
    const Json json = Json::parse(line);
    if (!json.contains("step")) continue;
    if (json["status"] != "skipped") r.ran.insert(json["step"].get<std::string>());
    if (json["status"] == "failed") r.failed.insert(json["step"].get<std::string>());
  }
  return r;
}

void Truncate(const fs::path& path) {
  fs::resize_file(path, fs::file_size(path) / 2);
}

void Corrupt(const fs::path& path) {
  std::string text = testing::ReadText(path);
  text[text.size() / 2] = text[text.size() / 2] == '7' ? '8' : '7';
  std::ofstream(path, std::ios::binary) << text;
}

TEST(BatchResume, RedoesExactlyTheStepsWhoseFilesChanged) {
  const testing::TempDir dir;
  const std::string base =
      dir.Write("base.json", testing::ReadText(SourcePath("samples/models/delta-mine-1990.json")));
  const std::string manifest = dir.Write(
      "manifest.json",
      Json({{"schema", "drillkit.batch/1"},
            {"output_dir", "fleet"},
            {"run", {"observe", "fit", "validate"}},
            {"model", base},
            {"strata", SourcePath("samples/strata/synthetic-test-bench.json")},
            {"holes", {{{"log", SourcePath("samples/logs/speed-steps-five-rocks.flac")}}}}})
          .dump());
  const fs::path hole = dir.path() / "fleet" / "speed-steps-five-rocks";
  const std::set<std::string> all = {"observe", "fit", "validate"};
  const std::set<std::string> none;
  ASSERT_EQ(RunBatch(manifest).ran, all);
  EXPECT_EQ(RunBatch(manifest).ran, none);

  Truncate(hole / "observations.csv");
  EXPECT_EQ(RunBatch(manifest).ran, std::set<std::string>{"observe"});
  Corrupt(hole / "observations.csv");
  EXPECT_EQ(RunBatch(manifest).ran, std::set<std::string>{"observe"});
  fs::remove(hole / "observations.csv");
  EXPECT_EQ(RunBatch(manifest).ran, std::set<std::string>{"observe"});

  // The validation that read the model runs again only when the re-fitted model differs from
  // the one it read (its provenance holds the second it was made).
  using Damage = void (*)(const fs::path&);
  for (const Damage damage :
       {Damage{Truncate}, Damage{[](const fs::path& path) { fs::remove(path); }}}) {
    const std::string fitted = testing::ReadText(hole / "model.json");
    damage(hole / "model.json");
    const std::set<std::string> ran = RunBatch(manifest).ran;
    const bool changed = testing::ReadText(hole / "model.json") != fitted;
    const std::set<std::string> expected =
        changed ? std::set<std::string>{"fit", "validate"} : std::set<std::string>{"fit"};
    EXPECT_EQ(ran, expected);
  }

  for (const char* output :
       {"speed-steps-five-rocks.validation.csv", "speed-steps-five-rocks.validation.svg"}) {
    SCOPED_TRACE(output);
    Corrupt(hole / output);
    EXPECT_EQ(RunBatch(manifest).ran, std::set<std::string>{"validate"});
    fs::remove(hole / output);
    EXPECT_EQ(RunBatch(manifest).ran, std::set<std::string>{"validate"});
  }

  std::ofstream(hole / "observe.record.json") << "{not json";
  EXPECT_EQ(RunBatch(manifest).ran, std::set<std::string>{"observe"});
  EXPECT_EQ(RunBatch(manifest).ran, none);

  // An input changed: the base model the fit starts from.
  Json changed = Json::parse(testing::ReadText(base));
  changed["provenance"]["notes"] = "edited by the test";
  std::ofstream(base) << changed.dump(2);
  const std::string fitted = testing::ReadText(hole / "model.json");
  const std::set<std::string> ran = RunBatch(manifest).ran;
  EXPECT_TRUE(ran.contains("fit"));
  EXPECT_FALSE(ran.contains("observe"));
  EXPECT_EQ(ran.contains("validate"), testing::ReadText(hole / "model.json") != fitted);
}

TEST(BatchResume, AFailedStepIsNeverReportedDone) {
  const testing::TempDir dir;
  const std::string base = dir.Write("base.json", "{\"schema\": \"drillkit.model/1\"}");
  const std::string manifest = dir.Write(
      "manifest.json",
      Json({{"schema", "drillkit.batch/1"},
            {"output_dir", "fleet"},
            {"run", {"observe", "validate"}},
            {"model", base},
            {"strata", SourcePath("samples/strata/synthetic-test-bench.json")},
            {"holes", {{{"log", SourcePath("samples/logs/speed-steps-five-rocks.flac")}}}}})
          .dump());
  for (int attempt = 0; attempt < 2; ++attempt) {
    const Rerun r = RunBatch(manifest);
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_EQ(r.failed, std::set<std::string>{"validate"});
    EXPECT_EQ(r.ran, (attempt == 0 ? std::set<std::string>{"observe", "validate"}
                                   : std::set<std::string>{"validate"}));
  }
  std::ofstream(base) << testing::ReadText(SourcePath("samples/models/delta-mine-1990.json"));
  const Rerun fixed = RunBatch(manifest);
  EXPECT_EQ(fixed.exit_code, 0);
  EXPECT_EQ(fixed.ran, std::set<std::string>{"validate"});
}

// A fit that writes what it could and names what it could not (exit 3) is a partial hole:
// reported as such, the later steps still run, and the batch exits 3.
TEST(BatchResume, AHoleWithARockNotWrittenIsPartial) {
  const testing::TempDir dir;
  Json strata =
      Json::parse(testing::ReadText(SourcePath("samples/strata/synthetic-test-bench.json")));
  strata["layers"].push_back({{"top_ft", 125.0}, {"bottom_ft", 150.0}, {"rock", "granite"}});
  const std::string manifest = dir.Write(
      "manifest.json",
      Json({{"schema", "drillkit.batch/1"},
            {"output_dir", "fleet"},
            {"run", {"fit"}},
            {"model", SourcePath("samples/models/delta-mine-1990.json")},
            {"strata", dir.Write("strata.json", strata.dump())},
            {"holes", {{{"log", SourcePath("samples/logs/speed-steps-five-rocks.flac")}}}}})
          .dump());
  const auto run = testing::RunDrillkit({"batch", manifest});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_THAT(run.err, ::testing::HasSubstr("0 of 1 holes failed and 1 are partial"));
  EXPECT_THAT(run.out, ::testing::HasSubstr("\"status\":\"partial\""));
  EXPECT_THAT(run.out, ::testing::HasSubstr("\"partial\":1"));
  EXPECT_THAT(testing::ReadText(dir.path() / "fleet" / "speed-steps-five-rocks" / "fit.log"),
              ::testing::HasSubstr("not written: granite"));
}

// Logs of one name in different folders get different holes; a path ending in ".." cannot
// name a folder outside the output.
TEST(BatchResume, HoleIdsAreUniqueAndSafe) {
  const testing::TempDir dir;
  const std::string log = SourcePath("samples/logs/speed-steps-five-rocks.flac");
  for (const char* bench : {"bench1", "bench2"}) {
    fs::create_directories(dir.path() / bench);
    fs::copy_file(log, dir.path() / bench / "hole.flac");
    fs::copy_file(SourcePath("samples/logs/speed-steps-five-rocks.channels.json"),
                  dir.path() / bench / "hole.channels.json");
  }
  const std::string manifest = dir.Write(
      "manifest.json", Json({{"schema", "drillkit.batch/1"},
                             {"output_dir", "fleet"},
                             {"run", {"observe"}},
                             {"strata", SourcePath("samples/strata/synthetic-test-bench.json")},
                             {"holes",
                              {{{"log", "bench1/hole.flac"}},
                               {{"log", "bench2/hole.flac"}},
                               {{"log", "bench1/.."}}}}})
                           .dump());
  const auto run = testing::RunDrillkit({"batch", manifest});
  EXPECT_EQ(run.exit_code, 3);  // the ".." hole is a folder, not a log
  std::set<std::string> holes;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);) {
    const Json json = Json::parse(line);
    if (json.contains("hole")) holes.insert(json["hole"].get<std::string>());
  }
  EXPECT_EQ(holes, (std::set<std::string>{"bench1_hole", "bench2_hole", "hole"}));
  EXPECT_TRUE(fs::exists(dir.path() / "fleet" / "bench1_hole" / "observations.csv"));
  EXPECT_TRUE(fs::exists(dir.path() / "fleet" / "bench2_hole" / "observations.csv"));
  EXPECT_FALSE(fs::exists(dir.path() / "observe.log"));
}

}  // namespace
}  // namespace drillkit::cli

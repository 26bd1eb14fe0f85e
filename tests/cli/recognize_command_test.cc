// drillkit synth --random-strata and drillkit recognize as a user runs them: the column the
// synth drew, the column recognised from its log, and the refusals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/json_reader.h"
#include "model/strata.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;
using testing::SourcePath;

const std::string kModel = "samples/models/delta-mine-1990.json";

// Seed 7's column holds no Lawson-Sandy pair but its last layer (docs/recognition.md): its
// first six layers are recognised, each interface within one 0.25 ft interval.
TEST(RecognizeCommand, RecognisesTheRandomColumnTheSynthDrew) {
  testing::TempDir dir;
  const std::string log = (dir.path() / "hole.flac").string();
  const auto synth =
      RunDrillkit({"synth", "--model", SourcePath(kModel), "--random-strata", "7", "--protocol",
                   SourcePath("samples/protocols/production-drilling.json"), "-o", log});
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  EXPECT_THAT(synth.out, HasSubstr("hole.strata.json (the random column: 7 layers"));
  const model::Strata truth = model::ReadStrataFile((dir.path() / "hole.strata.json").string());
  const std::string strata = (dir.path() / "found.json").string();
  const std::string table = (dir.path() / "found.csv").string();
  const auto run = RunDrillkit({"recognize", log, "--model", SourcePath(kModel), "--interval",
                                "0.25", "ft", "-o", strata, "--table", table});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("no residual spread for any law: ln spread 0.1 assumed"));
  const model::Strata found = model::ReadStrataFile(strata);
  ASSERT_EQ(found.layers().size(), truth.layers().size());
  for (std::size_t l = 0; l + 1 < truth.layers().size(); ++l) {
    SCOPED_TRACE(l);
    EXPECT_EQ(found.layers()[l].rock_id, truth.layers()[l].rock_id);
    EXPECT_NEAR(found.layers()[l].bottom_ft, truth.layers()[l].bottom_ft, 0.25);
  }
  std::ifstream csv(table);
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("rock,probability,interval_rock,interval_probability,"
                                "p_anvil_rock_sandstone"));
  const nlohmann::json written = ReadJsonFile(strata);
  for (const auto& layer : written["layers"]) {
    EXPECT_GE(layer["confidence"].get<double>(), 0.0);
    EXPECT_LE(layer["confidence"].get<double>(), 1.0);
  }
  EXPECT_THAT(header, HasSubstr("p_unknown,specific_energy_psi,drillability_in_per_rev_per_kpsi"));

  // With the true column as the strata prior (a neighbour's that matched exactly), the last
  // layer's shale is told too, and every interface stays where the log puts it.
  const auto prior =
      RunDrillkit({"recognize", log, "--model", SourcePath(kModel), "--interval", "0.25", "ft",
                   "--strata-prior", (dir.path() / "hole.strata.json").string(), "-o", strata});
  ASSERT_EQ(prior.exit_code, 0) << prior.err;
  EXPECT_THAT(prior.out, HasSubstr("strata prior: 7 layers, trusted with 0.8"));
  const model::Strata told = model::ReadStrataFile(strata);
  ASSERT_EQ(told.layers().size(), truth.layers().size());
  for (std::size_t l = 0; l < truth.layers().size(); ++l) {
    SCOPED_TRACE(l);
    EXPECT_EQ(told.layers()[l].rock_id, truth.layers()[l].rock_id);
    EXPECT_NEAR(told.layers()[l].bottom_ft, found.layers()[l].bottom_ft, 0.25);
  }
}

TEST(RecognizeCommand, RefusesBadInputInOneLineAndWritesNothing) {
  testing::TempDir dir;
  const std::string strata = (dir.path() / "found.json").string();
  const auto bad_interval =
      RunDrillkit({"recognize", SourcePath("samples/logs/feed-steps-five-rocks.flac"), "--model",
                   SourcePath(kModel), "--interval", "-1", "-o", strata});
  EXPECT_EQ(bad_interval.exit_code, 2);
  EXPECT_THAT(bad_interval.err, HasSubstr("--interval"));
  const auto no_log = RunDrillkit({"recognize", (dir.path() / "none.flac").string(), "--model",
                                   SourcePath(kModel), "-o", strata});
  EXPECT_EQ(no_log.exit_code, 2);
  EXPECT_THAT(no_log.err, HasSubstr("none"));
  const auto both =
      RunDrillkit({"synth", "--model", SourcePath(kModel), "--random-strata", "1", "--strata",
                   SourcePath("samples/strata/synthetic-test-bench.json"), "--protocol",
                   SourcePath("samples/protocols/production-drilling.json"), "-o",
                   (dir.path() / "x.flac").string()});
  EXPECT_EQ(both.exit_code, 2);
  const std::string absent = (dir.path() / "neighbours.json").string();
  const auto no_prior =
      RunDrillkit({"recognize", SourcePath("samples/logs/feed-steps-five-rocks.flac"), "--model",
                   SourcePath(kModel), "--strata-prior", absent, "-o", strata});
  EXPECT_EQ(no_prior.exit_code, 2);
  EXPECT_THAT(no_prior.err, HasSubstr(absent));
  EXPECT_EQ(testing::LineCount(no_prior.err), 1);
  const auto no_doubt =
      RunDrillkit({"recognize", SourcePath("samples/logs/feed-steps-five-rocks.flac"), "--model",
                   SourcePath(kModel), "--prior-doubt", "0", "-o", strata});
  EXPECT_EQ(no_doubt.exit_code, 2);
  EXPECT_THAT(no_doubt.err, HasSubstr("--prior-doubt"));
  EXPECT_TRUE(dir.Entries().empty());
}

}  // namespace
}  // namespace drillkit::cli

// The validate stage: a log replayed through the model it was synthesised from, and a strata
// column naming a rock the model lacks refused before any log is read.
#include "pipeline/validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "model/model_file.h"
#include "regression/analysis_series.h"
#include "tests/test_support.h"

namespace drillkit::pipeline {
namespace {

using testing::SourcePath;

// The bound of the replay's own test (tests/validation/replay_test.cc): with the generating
// model every channel fits above 80 % over the whole log. Streamed from the log, the replay
// gives every sample and the same figures, to the bit, as the replay of the series held whole.
TEST(ValidateLog, TheGeneratingModelFitsItsLog) {
  const model::DrillModel model =
      model::ReadModelFile(SourcePath("samples/models/delta-mine-1990.json"));
  const model::Strata strata =
      model::ReadStrataFile(SourcePath("samples/strata/synthetic-test-bench.json"));
  const std::string log = SourcePath("samples/logs/feed-steps-five-rocks.flac");
  std::vector<validation::ReplaySample> samples;
  std::vector<std::string> rocks;  // a sample's rock_id lasts only as long as the call
  const validation::ReplaySummary r =
      ValidateLog(log, "", model, strata, [&](const validation::ReplaySample& s) {
        samples.push_back(s);
        rocks.emplace_back(s.rock_id);
      });
  for (std::size_t c = 0; c < 4; ++c) EXPECT_GT(r.overall[c].fit_percent, 80.0) << c;
  EXPECT_EQ(r.per_rock.size(), 5u);

  regression::SeriesSettings settings;
  settings.friction = model.rotation_friction;
  settings.others = {acquisition::Quantity::kFeedSetpoint,
                     acquisition::Quantity::kRotarySpeedSetpoint};
  const validation::Replay whole =
      validation::ReplayLog(regression::DeriveSeriesOfFile(log, "", settings), model, strata);
  ASSERT_EQ(samples.size(), whole.time_s.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ASSERT_EQ(samples[k].time_s, whole.time_s[k]);
    ASSERT_EQ(rocks[k], whole.RockAt(k));
    for (std::size_t c = 0; c < 4; ++c) {
      const double a = samples[k].simulated[c], b = whole.simulated[c][k];
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << k << " " << c;
    }
  }
  for (std::size_t c = 0; c < 4; ++c) {
    EXPECT_EQ(r.overall[c].fit_percent, whole.overall[c].fit_percent);
    EXPECT_EQ(r.overall[c].samples, whole.overall[c].samples);
  }
  ASSERT_EQ(r.partings.size(), whole.partings.size());
  for (std::size_t i = 0; i < r.partings.size(); ++i) {
    EXPECT_EQ(r.partings[i].start_s, whole.partings[i].start_s);
    EXPECT_EQ(r.partings[i].peak_error, whole.partings[i].peak_error);
  }
}

TEST(RequireStrataRocks, ARockTheModelLacksIsNamed) {
  model::DrillModel model = model::ReadModelFile(SourcePath("samples/models/delta-mine-1990.json"));
  model.rocks.erase("sandy_shale");
  const model::Strata strata =
      model::ReadStrataFile(SourcePath("samples/strata/synthetic-test-bench.json"));
  try {
    RequireStrataRocks(model, "m.json", strata, "s.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "s.json: layers: expected rocks the model has; m.json has no sandy_shale");
  }
}

}  // namespace
}  // namespace drillkit::pipeline

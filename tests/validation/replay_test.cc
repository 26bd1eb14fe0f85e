// Replays against truth: the sample log replayed through the model that generated it
// matches it closely; the same log through a model whose R laws are 30 % fast does not, and
// the replay says so in R (a systematic error is no parting: partings are local).
#include "validation/replay.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/model_file.h"
#include "tests/test_support.h"

namespace drillkit::validation {
namespace {

struct Logged {
  regression::AnalysisSeries series;
  model::DrillModel model;
  model::Strata strata;
};

Logged FeedSteps() {
  model::DrillModel m =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  regression::SeriesSettings settings;
  settings.friction = m.rotation_friction;
  return {regression::DeriveSeriesOfFile(
              testing::SourcePath("samples/logs/feed-steps-five-rocks.flac"), "", settings),
          m,
          model::ReadStrataFile(testing::SourcePath("samples/strata/synthetic-test-bench.json"))};
}

// With the generating model every channel fits above 80 % over the whole log and in every
// rock (the feed is driven by the measured W, so its actuator's 0.5 s lag counts twice at
// each step: the partings the replay lists are those steps).
TEST(ReplayLog, TheGeneratingModelFitsItsLog) {
  const Logged l = FeedSteps();
  const Replay r = ReplayLog(l.series, l.model, l.strata);
  EXPECT_TRUE(r.used_speed_setpoint);
  EXPECT_FALSE(r.used_feed_setpoint);
  ASSERT_EQ(r.time_s.size(), l.series.rows.size());
  for (std::size_t c = 0; c < 4; ++c) {
    SCOPED_TRACE(kChannelNames[c]);
    EXPECT_GT(r.overall[c].fit_percent, 80.0);
    EXPECT_GT(r.overall[c].samples, 20000);
  }
  EXPECT_EQ(r.per_rock.size(), 5u);
  for (const RockFit& rock : r.per_rock)
    EXPECT_GT(rock.channels[kRpm].fit_percent, 90.0) << rock.rock;
}

TEST(ReplayLog, AWrongModelShowsInR) {
  Logged l = FeedSteps();
  const double right = ReplayLog(l.series, l.model, l.strata).overall[kRate].fit_percent;
  for (auto& [id, rock] : l.model.rocks) rock.penetration_rate.K *= 1.3;
  const Replay wrong = ReplayLog(l.series, l.model, l.strata);
  EXPECT_LT(wrong.overall[kRate].fit_percent, right - 20.0);
  // The simulated R is above the log's on average: by less than 30 %, since the plant,
  // drilling faster, reaches each next rock sooner than the log did.
  double simulated = 0.0, recorded = 0.0;
  for (std::size_t k = 0; k < wrong.time_s.size(); ++k) {
    if (!std::isfinite(wrong.recorded[kRate][k]) || !std::isfinite(wrong.simulated[kRate][k]))
      continue;
    simulated += wrong.simulated[kRate][k];
    recorded += wrong.recorded[kRate][k];
  }
  EXPECT_GT(simulated / recorded, 1.1);
  EXPECT_LT(simulated / recorded, 1.3);
}

}  // namespace
}  // namespace drillkit::validation

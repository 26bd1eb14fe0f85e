// Replays against truth: the sample log replayed through the model that generated it
// matches it closely; the same log through a model whose R laws are 30 % fast does not, and
// the replay says so in R (a systematic error is no parting: partings are local).
#include "validation/replay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

// The running sums against the definitions over the samples, two passes each: fit % =
// 100 (1 - ||y - y_hat|| / ||y - mean y||) and the RMS error over the samples where both are
// known, overall and per rock; a parting is a run of at least 0.5 s with the error beyond
// max(3 RMS, 5 % of the mean |y|), the largest three by |peak| per channel. Welford's
// one-pass spread differs from the two-pass one by rounding: 1e-9 of a percent.
TEST(ReplayLog, FitsAndPartingsAreTheirDefinitionsOverTheSamples) {
  const Logged l = FeedSteps();
  const Replay r = ReplayLog(l.series, l.model, l.strata);
  const std::size_t n = r.time_s.size();
  const auto fit = [&](std::size_t c, int rock) {
    double mean = 0.0, error = 0.0, spread = 0.0;
    int both = 0;
    const auto counted = [&](std::size_t k) {
      return (rock == -2 || r.rock[k] == rock) && std::isfinite(r.recorded[c][k]) &&
             std::isfinite(r.simulated[c][k]);
    };
    for (std::size_t k = 0; k < n; ++k)
      if (counted(k)) mean += r.recorded[c][k], ++both;
    mean /= both;
    for (std::size_t k = 0; k < n; ++k) {
      if (!counted(k)) continue;
      error += std::pow(r.recorded[c][k] - r.simulated[c][k], 2);
      spread += std::pow(r.recorded[c][k] - mean, 2);
    }
    return ChannelFit{100.0 * (1.0 - std::sqrt(error / spread)), std::sqrt(error / both), both};
  };
  std::size_t partings = 0;
  for (std::size_t c = 0; c < 4; ++c) {
    SCOPED_TRACE(kChannelNames[c]);
    const ChannelFit all = fit(c, -2);
    EXPECT_EQ(r.overall[c].samples, all.samples);
    EXPECT_NEAR(r.overall[c].fit_percent, all.fit_percent, 1e-9);
    EXPECT_NEAR(r.overall[c].rms_error, all.rms_error, 1e-12 * all.rms_error);
    for (const RockFit& rock : r.per_rock) {
      const auto index = std::find(r.rock_ids.begin(), r.rock_ids.end(), rock.rock);
      const ChannelFit expected = fit(c, static_cast<int>(index - r.rock_ids.begin()));
      EXPECT_EQ(rock.channels[c].samples, expected.samples) << rock.rock;
      EXPECT_NEAR(rock.channels[c].fit_percent, expected.fit_percent, 1e-9) << rock.rock;
    }
    double magnitude = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (std::isfinite(r.recorded[c][k]) && std::isfinite(r.simulated[c][k]))
        magnitude += std::abs(r.recorded[c][k]);
    }
    const double threshold = std::max(3.0 * all.rms_error, 0.05 * magnitude / all.samples);
    std::vector<Parting> runs;
    for (std::size_t k = 0; k < n;) {
      const auto beyond = [&](std::size_t j) {
        const double e = r.simulated[c][j] - r.recorded[c][j];
        return std::isfinite(e) && std::abs(e) > threshold;
      };
      if (!beyond(k)) {
        ++k;
        continue;
      }
      std::size_t end = k;
      double peak = 0.0;
      for (; end < n && beyond(end); ++end) {
        const double e = r.simulated[c][end] - r.recorded[c][end];
        if (std::abs(e) > std::abs(peak)) peak = e;
      }
      if (end - k >= 5)
        runs.push_back({static_cast<Channel>(c), r.time_s[k], r.time_s[end - 1], peak});
      k = end;
    }
    std::sort(runs.begin(), runs.end(), [](const Parting& a, const Parting& b) {
      return std::abs(a.peak_error) > std::abs(b.peak_error);
    });
    runs.resize(std::min<std::size_t>(runs.size(), 3));
    for (const Parting& expected : runs) {
      ASSERT_LT(partings, r.partings.size());
      const Parting& got = r.partings[partings++];
      EXPECT_EQ(got.channel, expected.channel);
      EXPECT_EQ(got.start_s, expected.start_s);
      EXPECT_EQ(got.end_s, expected.end_s);
      EXPECT_EQ(got.peak_error, expected.peak_error);
    }
  }
  EXPECT_EQ(partings, r.partings.size());
  EXPECT_GT(partings, 0u);
}

}  // namespace
}  // namespace drillkit::validation

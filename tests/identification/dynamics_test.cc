// Actuator identification against the synth's generating model (samples/models/
// delta-mine-1990.json: rotary wn 4.7 rad/s, zeta 0.65, delay 0.2 s; feed tau 0.3 s, delay
// 0.2 s) within the bounds: wn 5 %, zeta 0.05, delays 20 ms, tau 10 %.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "acquisition/channel_map.h"
#include "core/error.h"
#include "identification/actuator_fit.h"
#include "tests/test_support.h"

namespace drillkit::identification {
namespace {

using ::testing::HasSubstr;

DynamicsSeries Series(const std::string& path) {
  return DeriveDynamicsSeries(path, acquisition::SidecarMapPath(path));
}

// The field layout records the rotary set-point but not the feed's (section 4.2): the
// rotary actuator is fitted against its set-point, the feed's time constant from the
// responses alone, its delay assumed.
TEST(Identification, FieldLayoutActuatorLog) {
  const DynamicsSeries s = Series(testing::SourcePath("samples/logs/actuator-steps.flac"));
  EXPECT_DOUBLE_EQ(s.rate_hz, 200.0);
  EXPECT_EQ(s.rpm.size(), 22200u);  // 111 s at 200 Hz
  EXPECT_TRUE(s.feed_setpoint_psi.empty());
  const ActuatorFit rotary = FitRotaryActuator(s);
  EXPECT_EQ(rotary.steps, 6);  // the steps between running speeds in air
  EXPECT_NEAR(rotary.Rotary()->wn_rad_per_s.value, 4.7, 0.05 * 4.7);
  EXPECT_NEAR(rotary.Rotary()->zeta.value, 0.65, 0.05);
  EXPECT_NEAR(rotary.Rotary()->delay_s.value, 0.2, 0.02);
  // In air the droop (eq 6.3) and friction line scale the response by 1 / (1 + k c1).
  EXPECT_NEAR(rotary.Rotary()->gain.value, 1.0 / (1.0 + 0.005 * 1.8443), 0.005);
  EXPECT_GT(rotary.fit_percent, 95.0);
  EXPECT_LT(rotary.parameters[0].se, 0.05);
  const ActuatorFit feed = FitFeedActuator(s, 0.15);
  EXPECT_EQ(feed.steps, 5);
  EXPECT_NEAR(feed.Feed()->tau_s.value, 0.3, 0.1 * 0.3);
  EXPECT_DOUBLE_EQ(feed.Feed()->delay_s.value, 0.15);
  EXPECT_THAT(feed.notes.at(0), HasSubstr("no feed set-point recorded: the delay is assumed"));
}

// The full layout records the feed set-point too: its delay is fitted.
TEST(Identification, FullLayoutFitsTheFeedDelay) {
  const testing::TempDir dir;
  const std::string log = (dir.path() / "full.w64").string();
  const auto run = testing::RunDrillkit(
      {"synth", "--model", testing::SourcePath("samples/models/delta-mine-1990.json"), "--strata",
       testing::SourcePath("samples/strata/synthetic-test-bench.json"), "--protocol",
       testing::SourcePath("samples/protocols/actuator-steps.json"), "-o", log, "--layout", "full",
       "--seed", "3"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const DynamicsSeries s = Series(log);
  ASSERT_FALSE(s.feed_setpoint_psi.empty());
  const ActuatorFit feed = FitFeedActuator(s, 0.0);
  EXPECT_NEAR(feed.Feed()->tau_s.value, 0.3, 0.1 * 0.3);
  EXPECT_NEAR(feed.Feed()->delay_s.value, 0.2, 0.02);
  EXPECT_NEAR(feed.Feed()->gain.value, 1.0, 0.01);
  EXPECT_GT(feed.fit_percent, 95.0);
}

// Steps of a built level: plateaus of 2 s, the first sample off each found exactly.
TEST(FindSteps, BuiltLevel) {
  std::vector<double> level;
  for (const double v : {10.0, 30.0, 30.0, 0.0, 50.0}) level.insert(level.end(), 400, v);
  const std::vector<Step> steps = FindSteps(level, 200.0, {});
  ASSERT_EQ(steps.size(), 3u);  // 30 -> 30 is no step
  EXPECT_EQ(steps[0].at, 400u);
  EXPECT_DOUBLE_EQ(steps[0].from, 10.0);
  EXPECT_DOUBLE_EQ(steps[0].to, 30.0);
  EXPECT_EQ(steps[1].at, 1200u);
  EXPECT_EQ(steps[2].at, 1600u);
  EXPECT_EQ(steps[0].start, 300u);  // 0.5 s ahead
}

TEST(Identification, WhatCannotBeFittedSaysWhy) {
  // 100 Hz: too slow for the 200 Hz series.
  const std::string slow = testing::SourcePath("samples/logs/feed-steps-five-rocks.flac");
  try {
    Series(slow);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected a whole multiple (2 or more) of the 200 Hz"));
  }
  DynamicsSeries none;
  none.rpm.assign(1000, 60.0);
  none.feed_psi.assign(1000, 0.0);
  EXPECT_THROW(FitRotaryActuator(none), NoResultError);  // no set-point
  none.rpm_setpoint.assign(1000, 60.0);
  EXPECT_THROW(FitRotaryActuator(none), NoResultError);  // no step
  EXPECT_THROW(FitFeedActuator(none, 0.2), NoResultError);
}

}  // namespace
}  // namespace drillkit::identification

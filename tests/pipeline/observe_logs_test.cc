// The logs-to-observations stage as a library call: what it returns for the sample logs,
// whose generating model (samples/models/delta-mine-1990.json) is known, and its messages.
#include "pipeline/observe_logs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/error.h"
#include "model/model_file.h"
#include "pipeline/actuators.h"
#include "tests/test_support.h"

namespace drillkit::pipeline {
namespace {

using ::testing::HasSubstr;
using testing::SourcePath;
using ::testing::StartsWith;

const std::string kFeedLog = "samples/logs/feed-steps-five-rocks.flac";
const std::string kSpeedLog = "samples/logs/speed-steps-five-rocks.flac";

ObserveRequest SampleRequest() {
  ObserveRequest r;
  r.logs = {SourcePath(kFeedLog), SourcePath(kSpeedLog)};
  return r;
}

model::Strata BenchStrata() {
  return model::ReadStrataFile(SourcePath("samples/strata/synthetic-test-bench.json"));
}

// Each log's rows, counted from the table.
std::map<std::string, int> RowsByLog(const regression::ObservationTable& table) {
  std::map<std::string, int> rows;
  for (const std::string& log : table.logs) ++rows[log];
  return rows;
}

// The friction line is fitted to the in-air states of both logs and comes back within the
// generating model's 325 + 1.8443 N psi (the bounds of the CLI's own fit test: 10 psi and
// 5 %, a few times the fit's standard errors). Every row has its P_dist: the series leave
// the library complete.
TEST(ObserveLogs, SampleLogsGiveStatesWithPDistAndSayWhatTheyFound) {
  ObserveRequest r = SampleRequest();
  r.logs.push_back(SourcePath("samples/logs/actuator-steps.flac"));  // the states in air
  const ObservedLogs observed = ObserveLogs(r, BenchStrata());
  ASSERT_TRUE(observed.friction_fit);
  EXPECT_NEAR(observed.friction->offset_psi, 325.0, 10.0);
  EXPECT_NEAR(observed.friction->per_rpm_psi, 1.8443, 0.05 * 1.8443);
  ASSERT_EQ(observed.messages.size(), 4u);
  EXPECT_THAT(observed.messages[0], StartsWith("Friction line fitted to 7 states"));
  const std::map<std::string, int> rows = RowsByLog(observed.table);
  EXPECT_EQ(observed.messages[1], SourcePath(kFeedLog) + ": " +
                                      std::to_string(rows.at("feed-steps-five-rocks.flac")) +
                                      " states (from the speed set-point and the measured feed)");
  EXPECT_THAT(observed.messages[2],
              StartsWith(SourcePath(kSpeedLog) + ": " +
                         std::to_string(rows.at("speed-steps-five-rocks.flac")) + " states"));
  EXPECT_GT(observed.table.rows.size(), 30u);
  for (const regression::Observation& o : observed.table.rows) {
    EXPECT_TRUE(std::isfinite(o.dist)) << o.rock << " at " << o.depth_ft << " ft";
  }
}

// A given line is the one used, named, and P_dist is eq 5.9 of each state's means: the
// mean of a line is the line of the means (to rounding in the sums).
TEST(ObserveLogs, AGivenFrictionLineIsUsedAndNamed) {
  ObserveRequest r = SampleRequest();
  const model::RotationFriction line{300.0, 2.0, {}};
  r.friction = KnownFriction{line, "the line given"};
  const ObservedLogs observed = ObserveLogs(r, BenchStrata());
  EXPECT_FALSE(observed.friction_fit);
  EXPECT_EQ(observed.messages.front(), "Friction line from the line given: P_rot = 300 + 2 N psi");
  for (const regression::Observation& o : observed.table.rows) {
    EXPECT_NEAR(o.dist, o.rotation - line.RotPsi(o.rpm), 1e-6);
  }
}

// By depth: each log's count of intervals is said with the interval as the user gave it.
TEST(ObserveLogs, ByDepthSaysTheIntervalAsGiven) {
  ObserveRequest r = SampleRequest();
  r.observing = {true, 0.5 / 0.3048, "0.5 m"};
  const ObservedLogs observed = ObserveLogs(r, BenchStrata());
  const std::map<std::string, int> rows = RowsByLog(observed.table);
  EXPECT_EQ(observed.messages[1], SourcePath(kFeedLog) + ": " +
                                      std::to_string(rows.at("feed-steps-five-rocks.flac")) +
                                      " depth intervals of 0.5 m (on-bottom samples, depth "
                                      "from the head position (rod changes and pull-backs "
                                      "told))");
}

TEST(ObserveLogs, AnIntervalNotPositiveIsRefused) {
  ObserveRequest r = SampleRequest();
  r.observing = {true, -1.0, "-1 ft"};
  try {
    ObserveLogs(r, BenchStrata());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "observe: interval: expected a positive length, not -1 ft");
  }
}

// The actuator log's rotary steps give eq 6.2's parameters within the CLI fit test's 5 %;
// the 100 Hz logs have no dynamics series, each said with the reader's reason.
TEST(IdentifyActuators, TheActuatorLogGivesTheRotaryAndTheOthersSayWhyNot) {
  const IdentifiedActuators a = IdentifyActuators(
      DeriveDynamics({SourcePath("samples/logs/actuator-steps.flac"), SourcePath(kFeedLog)}, ""),
      0.2);
  ASSERT_TRUE(a.rotary);
  EXPECT_NEAR(a.rotary->Rotary()->wn_rad_per_s.value, 4.7, 0.05 * 4.7);
  EXPECT_NEAR(a.rotary->Rotary()->zeta.value, 0.65, 0.05 * 0.65);
  ASSERT_EQ(a.messages.size(), 1u);
  EXPECT_EQ(a.messages[0], SourcePath(kFeedLog) +
                               ": sample rate: expected a whole multiple (2 or more) of the 200 "
                               "Hz dynamics series, got 100 Hz (no dynamics series, no actuator "
                               "fit)");
}

// With `dynamics`, each time-indexed log's 200 Hz series comes from the pass that reads its
// analysis series, and equals the series read on its own, sample for sample.
TEST(ObserveLogs, TheDynamicsSeriesComesFromTheSamePass) {
  ObserveRequest r;
  r.logs = {SourcePath("samples/logs/actuator-steps.flac"), SourcePath(kFeedLog)};
  r.dynamics = true;
  const ObservedLogs observed = ObserveLogs(r, BenchStrata());
  ASSERT_EQ(observed.dynamics.size(), 2u);
  ASSERT_TRUE(observed.dynamics[0].series);
  const std::vector<LogDynamics> alone = DeriveDynamics({r.logs[0]}, "");
  ASSERT_TRUE(alone[0].series);
  EXPECT_EQ(observed.dynamics[0].series->rpm, alone[0].series->rpm);
  EXPECT_EQ(observed.dynamics[0].series->feed_psi, alone[0].series->feed_psi);
  EXPECT_EQ(observed.dynamics[0].series->rpm_setpoint, alone[0].series->rpm_setpoint);
  EXPECT_GT(observed.dynamics[0].series->rpm.size(), 20000u);
  EXPECT_FALSE(observed.dynamics[1].series);
  EXPECT_THAT(observed.dynamics[1].none, HasSubstr("got 100 Hz"));
}

}  // namespace
}  // namespace drillkit::pipeline

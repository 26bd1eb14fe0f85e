// States found in the sample logs against their truth files: none missing, none extra,
// bounds within 1 s (4 s for a state that starts as the bit comes back on bottom after a rod
// change: the depth tracker knows the head has picked up the string only after 0.05 ft),
// and each observation's W, N and R within 1 % of the truth's steady values (R within 1 %
// + 2 ft/hr: the depth is quantised to 0.02 ft).
#include "regression/segmentation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "core/json_reader.h"
#include "model/model_file.h"
#include "regression/friction.h"
#include "tests/test_support.h"

namespace drillkit::regression {
namespace {

// The series as a log without set-point channels would give it.
AnalysisSeries WithoutSetPoints(AnalysisSeries series) {
  const std::size_t width = series.other_names.size();
  std::vector<double> others;
  for (std::size_t m = 0; m < series.rows.size(); ++m) {
    for (std::size_t c = 0; c < width; ++c) {
      if (series.other_names[c].find("setpoint") == std::string::npos)
        others.push_back(series.others[m * width + c]);
    }
  }
  series.others = std::move(others);
  for (std::size_t c = width; c-- > 0;) {
    if (series.other_names[c].find("setpoint") == std::string::npos) continue;
    const auto at = static_cast<long>(c);
    series.other_names.erase(series.other_names.begin() + at);
    series.other_quantities.erase(series.other_quantities.begin() + at);
  }
  return series;
}

AnalysisSeries SampleSeries(const std::string& name) {
  return DeriveSeriesOfFile(testing::SourcePath("samples/logs/" + name + ".flac"), "");
}

void CheckLog(const std::string& name, bool set_points) {
  SCOPED_TRACE(name + (set_points ? " with set-points" : " without set-points"));
  const AnalysisSeries series =
      set_points ? SampleSeries(name) : WithoutSetPoints(SampleSeries(name));
  const SegmentationReport report = FindStates(series);
  ASSERT_EQ(report.used_speed_setpoint, set_points);
  const auto truth = ReadJsonFile(testing::SourcePath("samples/logs/" + name + ".truth.json"));
  const auto& states = truth["states"];
  ASSERT_EQ(report.states.size(), states.size());
  const model::Strata strata =
      model::ReadStrataFile(testing::SourcePath("samples/strata/synthetic-test-bench.json"));
  const std::vector<Observation> observations = Observe(series, report.states, strata);
  for (std::size_t i = 0; i < states.size(); ++i) {
    SCOPED_TRACE(i);
    const State& found = report.states[i];
    const double start = states[i]["start_s"];
    bool after_rod_change = false;
    for (const auto& change : truth["rod_changes"]) {
      after_rod_change = after_rod_change || std::abs(change["end_s"].get<double>() - start) < 5.0;
    }
    EXPECT_NEAR(found.start_s, start, after_rod_change ? 4.0 : 1.0);
    EXPECT_NEAR(found.end_s, states[i]["end_s"].get<double>(), 1.0);
    EXPECT_EQ(found.stepped, states[i]["stepped"].get<std::string>());
    const auto& steady = states[i]["steady"];
    const Observation& o = observations[i];
    EXPECT_EQ(o.rock, states[i]["rock"].get<std::string>());
    EXPECT_NEAR(o.w, steady["feed_psi"].get<double>(), 0.01 * steady["feed_psi"].get<double>());
    EXPECT_NEAR(o.rpm, steady["rpm"].get<double>(), 0.01 * steady["rpm"].get<double>());
    EXPECT_NEAR(o.rate_ft_per_hr, steady["rate_ft_per_hr"].get<double>(),
                2.0 + 0.01 * steady["rate_ft_per_hr"].get<double>());
    // 30 s less the 5 s transient and 2 s tail at 10 Hz: 230 samples; 190 after a late start.
    EXPECT_GT(o.samples, after_rod_change ? 190 : 225);
    EXPECT_GT(o.valid_fraction, 0.99);
  }
}

// The field layout records the speed set-point but not the feed's (section 4.2); without
// any set-point channel the states come from the measured W and N alone.
TEST(FindStates, FeedStepsWithTheSpeedSetPoint) {
  CheckLog("feed-steps-five-rocks", true);
}
TEST(FindStates, FeedStepsWithoutSetPoints) {
  CheckLog("feed-steps-five-rocks", false);
}
TEST(FindStates, SpeedStepsWithTheSpeedSetPoint) {
  CheckLog("speed-steps-five-rocks", true);
}
TEST(FindStates, SpeedStepsWithoutSetPoints) {
  CheckLog("speed-steps-five-rocks", false);
}

// The rotary steps in air of the actuator log (bit off bottom, 8 s each) are found as
// in-air states, within 1 s of the truth's bounds, and their friction line is the model's
// (325 psi + 1.8443 psi per rev/min) within the 10 psi and 5 %, with the set-point
// and without it.
TEST(FindAirStates, RotaryStepsInAirGiveTheFrictionLine) {
  const auto truth =
      ReadJsonFile(testing::SourcePath("samples/logs/actuator-steps.truth.json"))["states"];
  const model::Strata strata =
      model::ReadStrataFile(testing::SourcePath("samples/strata/synthetic-test-bench.json"));
  for (const bool set_points : {true, false}) {
    SCOPED_TRACE(set_points ? "with set-points" : "without set-points");
    const AnalysisSeries series = set_points ? SampleSeries("actuator-steps")
                                             : WithoutSetPoints(SampleSeries("actuator-steps"));
    const SegmentationReport report = FindAirStates(series);
    std::vector<const nlohmann::json*> in_air;
    for (const auto& state : truth) {
      if (!state["bit_on_rock"].get<bool>()) in_air.push_back(&state);
    }
    ASSERT_EQ(report.states.size(), in_air.size());
    for (std::size_t i = 0; i < in_air.size(); ++i) {
      EXPECT_NEAR(report.states[i].start_s, (*in_air[i])["start_s"].get<double>(), 1.0) << i;
      EXPECT_NEAR(report.states[i].end_s, (*in_air[i])["end_s"].get<double>(), 1.0) << i;
    }
    const FrictionFit fit = FitFrictionLine(Observe(series, report.states, strata));
    EXPECT_NEAR(fit.line.offset_psi, 325.0, 10.0);
    EXPECT_NEAR(fit.line.per_rpm_psi, 1.8443, 0.05 * 1.8443);
    EXPECT_EQ(fit.line.fit.observations, 7);
  }
}

// Streamed through a LogObserver, which holds two minutes of rows, each state's and in-air
// state's observation is the batch average over the whole held series (Observe: the rows
// of its steady window found by time), dist from the friction line included: the sample
// logs' states and the 20 minutes of rows between them pass the window's edge.
TEST(LogObserver, StreamedObservationsAreTheWholeSeriesAverages) {
  const model::Strata strata =
      model::ReadStrataFile(testing::SourcePath("samples/strata/synthetic-test-bench.json"));
  const model::RotationFriction friction =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"))
          .rotation_friction;
  std::size_t states = 0, in_air = 0;
  for (const char* name : {"actuator-steps", "feed-steps-five-rocks", "speed-steps-five-rocks"}) {
    SCOPED_TRACE(name);
    const AnalysisSeries series = SampleSeries(name);
    LogObserver observer;
    observer.Begin(series);
    const std::size_t width = series.other_names.size();
    for (std::size_t m = 0; m < series.rows.size(); m += 7) {  // in uneven pieces
      const std::size_t count = std::min<std::size_t>(7, series.rows.size() - m);
      observer.Take(std::span(series.rows).subspan(m, count),
                    std::span(series.others).subspan(m * width, count * width));
    }
    observer.End();
    const std::vector<Observation> streamed = observer.Observations(strata, friction);
    const std::vector<Observation> whole =
        Observe(series, observer.states().states, strata, friction);
    const std::vector<Observation> streamed_air = observer.AirObservations(strata);
    const std::vector<Observation> air = Observe(series, observer.air_states().states, strata);
    ASSERT_EQ(streamed.size(), whole.size());
    ASSERT_EQ(streamed_air.size(), air.size());
    const auto same = [](const Observation& a, const Observation& b) {
      EXPECT_GT(a.samples, 0);
      EXPECT_EQ(a.samples, b.samples);
      EXPECT_EQ(a.rock, b.rock);
      for (const auto field : {&Observation::w, &Observation::rpm, &Observation::rotation,
                               &Observation::rate_ft_per_hr, &Observation::dist,
                               &Observation::dist_sd, &Observation::bailing_air_psi}) {
        EXPECT_TRUE(a.*field == b.*field || (std::isnan(a.*field) && std::isnan(b.*field)))
            << a.*field << " " << b.*field;
      }
    };
    for (std::size_t i = 0; i < whole.size(); ++i) same(streamed[i], whole[i]);
    for (std::size_t i = 0; i < air.size(); ++i) same(streamed_air[i], air[i]);
    states += whole.size();
    in_air += air.size();
  }
  EXPECT_GT(states, 40u);
  EXPECT_GT(in_air, 3u);
}

// An in-air plateau far longer than the observer's window of rows (600 s against two
// minutes) is averaged whole: a rotation pressure rising 0.1 psi a row at a steady 60 rev/min
// set-point, the steady window [start + 2 s, end - 0.5 s] of rows at 0.1 s, so the mean is the
// ramp's value at the window's middle and the count the rows in it.
TEST(LogObserver, AnInAirStateLongerThanTheWindowIsAveragedWhole) {
  AnalysisSeries series;
  series.rate_hz = 10.0;
  series.other_names = {"rotary_speed_setpoint"};
  series.other_quantities = {acquisition::Quantity::kRotarySpeedSetpoint};
  for (int m = 0; m < 6000; ++m) {
    SeriesRow row;
    row.time_s = 0.1 * m;
    row.rpm = 60.0;
    row.feed_psi = 0.0;
    row.rot_psi = 300.0 + 0.1 * m;
    row.on_bottom = false;
    series.rows.push_back(row);
    series.others.push_back(60.0);
  }
  LogObserver observer;
  observer.Begin(series);
  observer.Take(series.rows, series.others);
  observer.End();
  ASSERT_EQ(observer.air_states().states.size(), 1u);
  const State& state = observer.air_states().states[0];
  EXPECT_DOUBLE_EQ(state.start_s, 0.0);
  EXPECT_DOUBLE_EQ(state.end_s, 599.9);
  const std::vector<Observation> o = observer.AirObservations(model::Strata({{0.0, 1.0, "x"}}));
  ASSERT_EQ(o.size(), 1u);
  // Rows 20 (2.0 s) to 5994 (599.4 s): 5975 rows, mean row 3007.
  EXPECT_EQ(o[0].samples, 5975);
  EXPECT_NEAR(o[0].rotation, 300.0 + 0.1 * 3007, 1e-9);
  EXPECT_DOUBLE_EQ(o[0].rpm, 60.0);
}

}  // namespace
}  // namespace drillkit::regression

namespace drillkit::regression {
namespace {

// The synth's vibration scales with W N (its truth file says so, not a thesis model), so
// within a feed test the RMS grows state by state; the bailing air reads its 45 psi level
// (noise 1.5 psi, over 230 samples) until its transducer dies at 1500 s, and is unknown
// after.
TEST(Observe, VibrationRmsAndBailingAirWhereValid) {
  const std::string log = testing::SourcePath("samples/logs/feed-steps-five-rocks.flac");
  const AnalysisSeries series = DeriveSeriesOfFile(log, "");
  const SegmentationReport report = FindStates(series);
  const model::Strata strata =
      model::ReadStrataFile(testing::SourcePath("samples/strata/synthetic-test-bench.json"));
  const std::vector<Observation> observations = Observe(series, report.states, strata);
  ASSERT_EQ(observations.size(), 45u);
  for (std::size_t i = 1; i < observations.size(); ++i) {
    const Observation& a = observations[i - 1];
    const Observation& b = observations[i];
    if (a.state.test != b.state.test) continue;
    EXPECT_GT(b.vibration_axial_rms_g, a.vibration_axial_rms_g) << i;
    EXPECT_GT(b.vibration_transverse_rms_g, a.vibration_transverse_rms_g) << i;
  }
  for (const Observation& o : observations) {
    EXPECT_TRUE(std::isnan(o.vibration_longitudinal_rms_g));  // not recorded in the field layout
    if (o.state.steady_to_s < 1500.0) {
      EXPECT_NEAR(o.bailing_air_psi, 45.0, 0.5) << o.state.start_s;
    } else if (o.state.steady_from_s > 1500.0) {
      EXPECT_TRUE(std::isnan(o.bailing_air_psi)) << o.state.start_s;
    }
  }
}

}  // namespace
}  // namespace drillkit::regression

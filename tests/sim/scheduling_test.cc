#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/model_file.h"
#include "sim/controller.h"
#include "sim/feed_forward.h"
#include "sim/scenario_file.h"
#include "sim/simulation.h"
#include "tests/test_support.h"

namespace drillkit::sim {
namespace {

// The thesis's R/N loop, P only or PI, with the error filter out of the way (a 1 kHz pole
// keeps e^-628 per sample) and no computation delay, so one Update is one closed-form step.
ControllerSettings Scheduled(ControllerKind kind = ControllerKind::kScheduled) {
  ControllerSettings s;
  s.kind = kind;
  s.rn_loop = {4000.0, 500.0, 0.0, 1000.0};
  s.rot_loop = {0.05, 0.1, 0.0};
  s.computation_delay_samples = 0;
  return s;
}

// g = x (R/N) / W; the multiplier is reference / g from the first sample on (the estimate
// starts at its first value, so a constant input gives it exactly).
TEST(Scheduling, MultiplierIsTheReferenceOverTheLocalGain) {
  const ControllerSettings s = Scheduled();
  const Controller controller(s);
  const ControllerInputs inputs{0.45, 2000.0, 800.0, 0.5};
  ControllerState state = controller.Initial(800.0, inputs);
  for (int k = 0; k < 20; ++k) controller.Update(state, inputs);
  const double gain = 0.5 * 0.45 / 800.0;
  EXPECT_NEAR(state.gain.scale, 2.0e-4 / gain, 1e-12);
  EXPECT_NEAR(std::exp(state.gain.ln_gain), gain, 1e-15);
}

TEST(Scheduling, UnknownRockUsesTheFallbackExponent) {
  const ControllerSettings s = Scheduled();
  const Controller controller(s);
  const ControllerInputs inputs{0.45, 2000.0, 800.0};  // exponent NaN
  ControllerState state = controller.Initial(800.0, inputs);
  controller.Update(state, inputs);
  EXPECT_NEAR(state.gain.scale, 2.0e-4 / (0.75 * 0.45 / 800.0), 1e-12);
}

TEST(Scheduling, MultiplierIsBounded) {
  const ControllerSettings s = Scheduled();
  const Controller controller(s);
  // g = 1.2 * 1.8 / 150 = 1.44e-2: 2e-4 / g = 0.0139, below the 0.02 floor.
  ControllerInputs steep{1.8, 2000.0, 150.0, 1.2};
  ControllerState state = controller.Initial(150.0, steep);
  controller.Update(state, steep);
  EXPECT_DOUBLE_EQ(state.gain.scale, 0.02);
  // g = 0.3 * 0.05 / 2900 = 5.2e-6: 39x, above the ceiling of 10.
  ControllerInputs flat{0.05, 2000.0, 2900.0, 0.3};
  state = controller.Initial(2900.0, flat);
  controller.Update(state, flat);
  EXPECT_DOUBLE_EQ(state.gain.scale, 10.0);
  // Below min_feed_psi nothing is estimated and the multiplier stays at 1.
  ControllerInputs unloaded{0.05, 2000.0, 5.0, 0.3};
  state = controller.Initial(5.0, unloaded);
  controller.Update(state, unloaded);
  EXPECT_DOUBLE_EQ(state.gain.scale, 1.0);
}

// When the estimate moves, the demand moves only by the integral's own step at the new
// multiplier: the proportional term's change is taken up by the integral.
TEST(Scheduling, GainChangeIsBumpless) {
  ControllerSettings s = Scheduled();
  s.schedule.estimate_lag_s = 0.2;
  const Controller controller(s);
  const ControllerInputs before{0.45, 2000.0, 800.0, 0.5};
  ControllerState state = controller.Initial(800.0, before);
  const double d1 = controller.Update(state, before);
  const double scale_before = state.gain.scale;
  ControllerInputs after = before;
  after.feed_psi = 1600.0;  // g halves: the multiplier climbs towards twice
  const double d2 = controller.Update(state, after);
  ASSERT_GT(state.gain.scale, 1.2 * scale_before);
  EXPECT_NEAR(d2 - d1, state.gain.scale * 500.0 * 0.05, 1e-9);
}

// Recursive least squares recovers x from ln(R/N) = c + x lag(ln W) with W excited.
TEST(Adaptive, RecoversTheExponentFromTheFeedAndRate) {
  const ControllerSettings s = Scheduled(ControllerKind::kAdaptive);
  const Controller controller(s);
  const double x = 0.614;
  const double c = -4.6;
  const double keep = std::exp(-0.1 / 0.1);  // the 0.1 s lag at 10 Hz
  double lagged = std::log(1000.0);
  const auto inputs_at = [&](int k) {
    const double feed_psi = 1000.0 * (1.0 + 0.3 * std::sin(0.7 * k) + 0.1 * std::sin(2.3 * k));
    lagged = keep * lagged + (1.0 - keep) * std::log(feed_psi);
    return ControllerInputs{std::exp(c + x * lagged), 2000.0, feed_psi};
  };
  ControllerInputs first{std::exp(c + x * lagged), 2000.0, 1000.0};
  ControllerState state = controller.Initial(1000.0, first);
  controller.Update(state, first);
  // The prior weighs 0.98^k against the data: after 600 samples, about 5e-6 of it is left.
  for (int k = 1; k < 600; ++k) controller.Update(state, inputs_at(k));
  EXPECT_NEAR(state.gain.exponent, x, 1e-6);
  EXPECT_NEAR(state.gain.rate.theta[0], c, 1e-5);
}

// The same on P_dist = a W^b (table 5.4), measured through the same lag: b is recovered to
// 1e-6 and ln a to 1e-5 in 600 samples, so the override's slope b P_rot / W needs nothing of
// the rock from the strata. Noise-free data of Anvil Rock Sandstone's law (a 11.756, b 0.707).
TEST(Adaptive, RecoversTheDisturbanceExponentToo) {
  const ControllerSettings s = Scheduled(ControllerKind::kAdaptive);
  const Controller controller(s);
  const double x = 0.614, c = -4.6, a = 11.756, b = 0.707;
  const double keep = std::exp(-0.1 / 0.1);
  double lagged = std::log(1000.0);
  const auto inputs_at = [&](int k) {
    const double feed_psi = 1000.0 * (1.0 + 0.3 * std::sin(0.7 * k) + 0.1 * std::sin(2.3 * k));
    lagged = keep * lagged + (1.0 - keep) * std::log(feed_psi);
    ControllerInputs in{std::exp(c + x * lagged), 2000.0, feed_psi};
    in.dist_psi = a * std::exp(b * lagged);
    return in;
  };
  ControllerInputs first{std::exp(c + x * lagged), 2000.0, 1000.0};
  first.dist_psi = a * std::exp(b * lagged);
  ControllerState state = controller.Initial(1000.0, first);
  EXPECT_DOUBLE_EQ(state.gain.dist_exponent, s.schedule.fallback_dist_exponent);
  controller.Update(state, first);
  for (int k = 1; k < 600; ++k) controller.Update(state, inputs_at(k));
  EXPECT_NEAR(state.gain.dist_exponent, b, 1e-6);
  EXPECT_NEAR(state.gain.dist.theta[0], std::log(a), 1e-5);
  EXPECT_NEAR(state.gain.exponent, x, 1e-6);
}

// The estimate stays within its bounds whatever the data say.
TEST(Adaptive, ExponentIsBounded) {
  const ControllerSettings s = Scheduled(ControllerKind::kAdaptive);
  const Controller controller(s);
  ControllerState state = controller.Initial(1000.0, {0.4, 2000.0, 1000.0});
  for (int k = 0; k < 200; ++k) {
    const double feed_psi = 1000.0 * (1.0 + 0.3 * std::sin(0.7 * k));
    // R/N falling steeply as W rises: a negative "exponent".
    controller.Update(state, {0.4 * std::pow(feed_psi / 1000.0, -3.0), 2000.0, feed_psi});
  }
  EXPECT_DOUBLE_EQ(state.gain.exponent, s.adaptive.min_exponent);
}

// The feed-forward's cap holds the demand, and the loop resumes from it without a jump: the
// first free sample adds only the integral's step.
TEST(FeedCap, HoldsTheDemandAndReleasesBumplessly) {
  ControllerSettings s = Scheduled(ControllerKind::kThesis);
  const Controller controller(s);
  ControllerInputs inputs{0.4, 2000.0, 1500.0};
  ControllerState state = controller.Initial(1500.0, inputs);
  inputs.feed_cap_psi = 1200.0;
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(controller.Update(state, inputs), 1200.0);
  inputs.feed_cap_psi = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(controller.Update(state, inputs), 1200.0 + 500.0 * 0.1, 1e-9);
}

// The P_rot override: the R/N loop's demand is capped at W + (preset - P_rot) / (b P_rot / W).
TEST(RotOverride, CapsTheDemandAtTheFeedForThePreset) {
  const Controller controller(Scheduled());
  // W 2000 psi, P_rot 2500 psi, b 0.8: slope 1 psi per psi, so the cap is 2000 + 300.
  const ControllerInputs inputs{0.2, 2500.0, 2000.0, 0.9, 0.8};
  ControllerState state = controller.Initial(2000.0, inputs);
  for (int k = 0; k < 10; ++k) EXPECT_LE(controller.Update(state, inputs), 2300.0 + 1e-9);
  EXPECT_NEAR(state.demand_psi, 2300.0, 1e-9);
  EXPECT_EQ(state.mode, Mode::kPenetrationPerRev);
  // The thesis kind has no override: its R/N loop runs on up.
  ControllerSettings thesis = Scheduled(ControllerKind::kThesis);
  const Controller plain(thesis);
  ControllerState free = plain.Initial(2000.0, inputs);
  for (int k = 0; k < 10; ++k) plain.Update(free, inputs);
  EXPECT_GT(free.demand_psi, 2300.0);
}

// While the feed-forward caps the demand a softer rock is at hand, so R/N is regulated even
// where P_rot would have the P_rot loop act.
TEST(FeedCap, RegulatesRnWhileCapped) {
  const Controller controller(Scheduled(ControllerKind::kThesis));
  ControllerInputs inputs{0.3, 3300.0, 2500.0};
  ControllerState state = controller.Initial(2500.0, inputs);
  controller.Update(state, inputs);
  ASSERT_EQ(state.mode, Mode::kRotationPressure);
  inputs.feed_cap_psi = 1200.0;
  EXPECT_DOUBLE_EQ(controller.Update(state, inputs), 1200.0);
  EXPECT_EQ(state.mode, Mode::kPenetrationPerRev);
}

TEST(FeedForward, FeedForPresetGivesThePreset) {
  model::PenetrationRateLaw law;
  law.K = 0.49012;
  law.x = 0.4889;
  law.y = 0.6191;
  for (const double rpm : {20.0, 45.0, 120.0}) {
    const double w = FeedForPresetPsi(law, 0.5, rpm);
    EXPECT_NEAR(law.RateFtPerHr(w, rpm) / (5.0 * rpm), 0.5, 1e-12);
  }
}

// Bankston Fork Limestone over Sandy Shale over Brereton Limestone.
TEST(FeedForward, CapsOnlyNearAnInterfaceIntoASofterRock) {
  const model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  const model::Strata strata({{0.0, 1.0, "bankston_fork_limestone"},
                              {1.0, 2.0, "sandy_shale"},
                              {2.0, 3.0, "brereton_limestone"}});
  ControllerSettings s = Scheduled(ControllerKind::kThesis);
  s.feed_forward.enabled = true;
  s.feed_forward.lead_s = 1.0;
  const FeedForward ff(model, strata, s);
  const double rate = 90.0;  // ft/hr: 1 s of drilling is 0.025 ft
  const double rpm = 118.0;
  const double shale = FeedForPresetPsi(model.RockById("sandy_shale").penetration_rate, 0.5, rpm);
  EXPECT_TRUE(std::isinf(ff.CapPsi(0.9, rate, rpm)));   // 4 s above the interface
  EXPECT_DOUBLE_EQ(ff.CapPsi(0.98, rate, rpm), shale);  // 0.8 s above it
  EXPECT_DOUBLE_EQ(ff.CapPsi(1.01, rate, rpm), shale);  // 0.4 s below it
  EXPECT_TRUE(std::isinf(ff.CapPsi(1.5, rate, rpm)));
  // Sandy Shale into the harder limestone: nothing to cap.
  EXPECT_TRUE(std::isinf(ff.CapPsi(1.99, rate, rpm)));
}

// At 90 ft/hr 1 s of drilling is 0.025 ft: with 0.1 ft more the window is 1 -+ 0.125 ft.
void ExpectWindowOfOneEighthFootAboutOneFoot(const FeedForward& ff) {
  const double rate = 90.0;
  EXPECT_TRUE(std::isinf(ff.CapPsi(0.87, rate, 118.0)));
  EXPECT_TRUE(std::isfinite(ff.CapPsi(0.88, rate, 118.0)));
  EXPECT_TRUE(std::isfinite(ff.CapPsi(1.12, rate, 118.0)));
  EXPECT_TRUE(std::isinf(ff.CapPsi(1.13, rate, 118.0)));
}

// The depth margin widens the window on both sides by its depth.
TEST(FeedForward, DepthMarginWidensTheWindow) {
  const model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  const model::Strata strata({{0.0, 1.0, "bankston_fork_limestone"}, {1.0, 2.0, "sandy_shale"}});
  ControllerSettings s = Scheduled(ControllerKind::kThesis);
  s.feed_forward.enabled = true;
  s.feed_forward.lead_s = 1.0;
  s.feed_forward.depth_margin_ft = 0.1;
  const FeedForward ff(model, strata, s);
  ExpectWindowOfOneEighthFootAboutOneFoot(ff);
}

// An interface's standard deviation (a column recognised from neighbouring holes) widens the
// window by interface_sd_margin of it: 0.05 ft at 2 sd is 0.1 ft, the margin of the test above.
// A rock the model lacks ("unknown") gets no cap, and no cap is made into it.
TEST(FeedForward, InterfaceSpreadWidensTheWindowAndAnUnknownRockIsLeftAlone) {
  const model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  const model::Strata strata({{0.0, 1.0, "bankston_fork_limestone"},
                              {1.0, 2.0, "sandy_shale", 0.05},
                              {2.0, 3.0, "unknown", 0.2},
                              {3.0, 4.0, "sandy_shale"}});
  ControllerSettings s = Scheduled(ControllerKind::kThesis);
  s.feed_forward.enabled = true;
  s.feed_forward.lead_s = 1.0;
  const FeedForward ff(model, strata, s);
  ExpectWindowOfOneEighthFootAboutOneFoot(ff);
  const double rate = 90.0;
  EXPECT_TRUE(std::isinf(ff.CapPsi(1.99, rate, 118.0)));  // into the unknown rock
  EXPECT_TRUE(std::isinf(ff.CapPsi(2.99, rate, 118.0)));  // out of it
  EXPECT_TRUE(std::isinf(ff.CapPsi(3.01, rate, 118.0)));
}

// The scheduled loop reads the rock at the bit from the column it believes: told Brereton
// Limestone (x 1.08) where the bit is in Sandy Shale (x 0.4889), it settles at the same feed
// with its multiplier smaller by 0.4889 / 1.08.
TEST(KnownStrata, ScheduleUsesTheBelievedRock) {
  const model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  Scenario scenario = ReadScenarioForModel(
      testing::SourcePath("samples/scenarios/robust/sandy_shale-130.json"), model);
  scenario.controller.kind = ControllerKind::kScheduled;
  const SimulationResult right = Simulate(model, scenario);
  scenario.known_strata = model::Strata({{0.0, 20.0, "brereton_limestone"}});
  const SimulationResult wrong = Simulate(model, scenario);
  // Both settled at R/N 0.5 within 1e-4 (40 s, the loop's time constant about 1 s).
  ASSERT_NEAR(right.samples.back().rn_in_per_rev, 0.5, 1e-4);
  ASSERT_NEAR(wrong.samples.back().rn_in_per_rev, 0.5, 1e-4);
  EXPECT_NEAR(wrong.samples.back().gain_scale / right.samples.back().gain_scale, 0.4889 / 1.08,
              1e-3);
}

// Issue 16's stall, driven: a plant the tuning never saw, Sandy Shale 3x faster than its
// model (K x 3) under Bankston Fork Limestone, and a 0.3 s feed delay, through the five layers
// of section 8.2 with the tuned scheduled loop. Entering the shale, R/N leaps far above its
// preset and the demand goes to 0 while the feed decays, as it must; once R/N is below the
// preset again the loop has to feed. A stall is a stretch of zero demand on bottom while the
// plant's R/N is below its preset. Before the fix the gain change's integral take-up wound
// the integral thousands of psi below 0 while the demand was held there: 26.6 s of stall at
// 20 rev/min, 4.1 s at 50, 1.4 s at 80. The bound is the 1 s; none is left.
TEST(Scheduling, NoStallEnteringARockThreeTimesFasterWithASlowFeed) {
  model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  model.rocks.at("sandy_shale").penetration_rate.K *= 3.0;
  model.feed_actuator.delay_s = 0.3;
  Scenario scenario =
      ReadScenarioForModel(testing::SourcePath("samples/scenarios/fig8-3-scheduled.json"), model);
  for (const double rpm : {20.0, 50.0, 80.0, 130.0}) {
    SCOPED_TRACE(rpm);
    scenario.schedule = OperatorSchedule(rpm);
    const SimulationResult run = Simulate(model, scenario);
    ASSERT_GT(run.end_depth_ft, 2.0);  // through the Sandy Shale (at 20 rev/min not to 5 ft)
    double longest_s = 0.0, since_s = -1.0;
    for (const Sample& sample : run.samples) {
      const bool stalled = sample.feed_demand_psi <= 0.0 &&
                           sample.rn_in_per_rev < scenario.controller.rn_preset_in_per_rev;
      if (stalled && since_s < 0.0) since_s = sample.time_s;
      if (!stalled && since_s >= 0.0) {
        longest_s = std::max(longest_s, sample.time_s - since_s);
        since_s = -1.0;
      }
    }
    EXPECT_LT(longest_s, 1.0);
  }
}

// A plant that is not what the controller believes: Sandy Shale twice as fast and 0.15
// steeper in W than the model says. The plant drills its own laws (R/N settles at the preset
// at the plant's W for it, eq 5.2 solved for W), while the schedule divides by the gain the
// believed x gives, g = x_model (R/N) / W; believing the plant instead, by x_plant.
TEST(Scheduling, APlantDrillsItsLawsWhileTheScheduleBelievesTheModel) {
  const model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  model::DrillModel plant = model;
  model::PenetrationRateLaw& law = plant.rocks.at("sandy_shale").penetration_rate;
  law.K *= 2.0;
  law.x += 0.15;
  const Scenario scenario = ReadScenarioForModel(
      testing::SourcePath("samples/scenarios/robust/sandy_shale-130.json"), model);
  Scenario scheduled = scenario;
  scheduled.controller.kind = ControllerKind::kScheduled;
  for (const bool believes_model : {true, false}) {
    SCOPED_TRACE(believes_model);
    const SimulationResult run =
        believes_model ? Simulate(plant, model, scheduled) : Simulate(plant, scheduled);
    const Sample& end = run.samples.back();
    EXPECT_NEAR(end.rn_in_per_rev, 0.5, 1e-3);
    const double speed_rpm = end.rpm;
    const double w_psi =
        std::pow(5.0 * 0.5 * speed_rpm / (law.K * std::pow(speed_rpm, law.y)), 1.0 / law.x);
    EXPECT_NEAR(end.feed_psi, w_psi, 2e-3 * w_psi);
    const double x = believes_model ? model.rocks.at("sandy_shale").penetration_rate.x : law.x;
    const double expected = 2e-4 / (x * end.rn_in_per_rev / end.feed_psi);
    EXPECT_NEAR(end.gain_scale, expected, 2e-3 * expected);
  }
}

}  // namespace
}  // namespace drillkit::sim

#include "control/tune.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "control/loop.h"
#include "model/model_file.h"
#include "sim/run_summary.h"
#include "sim/scenario_file.h"
#include "tests/test_support.h"

namespace drillkit::control {
namespace {

model::DrillModel DeltaMine() {
  return model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
}

sim::Scenario Sample(const model::DrillModel& model, const std::string& name) {
  return sim::ReadScenarioForModel(testing::SourcePath("samples/scenarios/" + name + ".json"),
                                   model);
}

std::vector<sim::Scenario> RobustGrid(const model::DrillModel& model) {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(testing::SourcePath("samples/scenarios/robust"))) {
    files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<sim::Scenario> scenarios;
  for (const std::string& file : files) scenarios.push_back(sim::ReadScenarioForModel(file, model));
  return scenarios;
}

Gains GainsOf(const sim::Scenario& scenario) {
  const sim::LoopSettings& loop = scenario.controller.rn_loop;
  return {loop.kp, loop.ki, loop.kv};
}

// A made-up run of 60 s in Sandy Shale at 130 rev/min: R/N 0.01 over the preset throughout,
// 90 % of the steady rate, P_rot over its maximum for 1.5 s; every term in closed form.
TEST(ScoreRun, TermsInClosedForm) {
  const model::DrillModel model = DeltaMine();
  sim::Scenario scenario = Sample(model, "robust/sandy_shale-130");
  const OperatingPoint point =
      FindOperatingPoint(model, "sandy_shale", 130.0, scenario.controller, scenario.plant);
  sim::SimulationResult run;
  for (int k = 0; k <= 600; ++k) {
    sim::Sample s;
    s.time_s = 0.1 * k;
    s.rpm_setpoint = 130.0;
    s.rn_in_per_rev = 0.51;
    s.rate_ft_per_hr = 0.9 * point.rate_ft_per_hr;
    s.feed_psi = 1100.0;
    s.rot_psi = k >= 100 && k < 115 ? 3300.0 : 2000.0;
    run.samples.push_back(s);
  }
  const CostWeights weights;
  const CaseCost c = ScoreRun(SteadyPoints(model, scenario), scenario, run, weights);
  EXPECT_NEAR(c.rn_error_in_per_rev, 0.01, 1e-12);
  EXPECT_NEAR(c.overshoot_in_per_rev, 0.01, 1e-12);
  EXPECT_NEAR(c.prot_over_s, 1.5, 1e-9);
  EXPECT_NEAR(c.rate_lost_fraction, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(c.feed_ptp_psi, 0.0);
  EXPECT_NEAR(c.settled_error_in_per_rev, 0.01, 1e-12);
  EXPECT_NEAR(c.cost, 1.0 + 0.2 + 1.5 + 5.0 + 0.0 + 0.25, 1e-9);
  EXPECT_FALSE(c.meets_targets);  // 1.5 s of P_rot over the 1 s allowed
  // Without the P_rot excursion the run would meet every target but the rate: 10 % lost
  // against the 5 % allowed. At 96 % of the steady rate it meets them all.
  for (sim::Sample& s : run.samples) s.rot_psi = 2000.0;
  EXPECT_FALSE(ScoreRun(SteadyPoints(model, scenario), scenario, run, weights).meets_targets);
  for (sim::Sample& s : run.samples) s.rate_ft_per_hr = 0.96 * point.rate_ft_per_hr;
  EXPECT_TRUE(ScoreRun(SteadyPoints(model, scenario), scenario, run, weights).meets_targets);
}

// A made-up run through the sandy shale to anvil rock interface at 130 rev/min, at the steady
// rate with R/N at the preset: 20 s in the sandy shale, with the demand at 0 and R/N at 0.4
// for 1.5 s from t = 8 s (a stall), then the anvil rock with the feed swinging 200 psi
// peak-to-peak. A layer drilled in less than min_settling_s (5 s) has no settled part: its
// swing is not judged after 3 s in the anvil rock, and is after 8 s.
TEST(ScoreRun, StallsAndTheSettledPartOfShortLayers) {
  const model::DrillModel model = DeltaMine();
  const sim::Scenario scenario = Sample(model, "robust/sandy_shale-to-anvil_rock_sandstone-130");
  const SteadyPoints points(model, scenario);
  const auto run_with = [&](double anvil_s) {
    sim::SimulationResult run;
    for (int k = 0; 0.1 * k <= 20.0 + anvil_s + 1e-9; ++k) {
      sim::Sample s;
      s.time_s = 0.1 * k;
      s.layer = s.time_s < 20.0 ? 0 : 1;
      s.depth_ft = s.layer == 0 ? 0.4 * s.time_s / 20.0 : 0.4 + 0.01 * (s.time_s - 20.0);
      s.rpm_setpoint = 130.0;
      const OperatingPoint& point =
          points.At(s.layer == 0 ? "sandy_shale" : "anvil_rock_sandstone", 130.0);
      s.rate_ft_per_hr = point.rate_ft_per_hr;
      s.rn_in_per_rev = 0.5;
      s.feed_psi = s.feed_demand_psi = 1000.0 + (s.layer == 1 && k % 10 < 5 ? 200.0 : 0.0);
      s.rot_psi = 2000.0;
      if (k >= 80 && k < 95) {
        s.feed_demand_psi = 0.0;
        s.rn_in_per_rev = 0.4;
      }
      run.samples.push_back(s);
    }
    return ScoreRun(points, scenario, run, {});
  };
  const CaseCost short_anvil = run_with(3.0);
  EXPECT_NEAR(short_anvil.stall_s, 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(short_anvil.feed_ptp_psi, 0.0);
  ASSERT_EQ(MissedTargets(short_anvil).size(), 1u);
  EXPECT_EQ(MissedTargets(short_anvil)[0].Text(), "feed stalled 1.5 s (<= 1)");
  const CaseCost long_anvil = run_with(8.0);
  EXPECT_NEAR(long_anvil.feed_ptp_psi, 200.0, 1e-9);
  EXPECT_FALSE(long_anvil.meets_targets);
}

// The cases are independent: the evaluation is the same on one thread or two.
TEST(Evaluate, DoesNotDependOnTheThreadCount) {
  const model::DrillModel model = DeltaMine();
  const std::vector<sim::Scenario> scenarios = {Sample(model, "robust/sandy_shale-30"),
                                                Sample(model, "robust/lawson_shale-40"),
                                                Sample(model, "robust/brereton_limestone-130")};
  const Gains gains{4000.0, 500.0, 50.0};
  const Evaluation one = Evaluate(model, scenarios, sim::ControllerKind::kScheduled, gains, {}, 1);
  const Evaluation two = Evaluate(model, scenarios, sim::ControllerKind::kScheduled, gains, {}, 2);
  EXPECT_EQ(one.cost, two.cost);
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    EXPECT_EQ(one.cases[i].cost, two.cases[i].cost);
  }
}

// The search never ends above its best grid point, and on a small set it improves on the
// thesis's own gains for the scheduled kind.
TEST(Tune, ImprovesOnTheGridAndMeetsTheTargets) {
  const model::DrillModel model = DeltaMine();
  const std::vector<sim::Scenario> scenarios = {
      Sample(model, "robust/sandy_shale-20"), Sample(model, "robust/anvil_rock_sandstone-130"),
      Sample(model, "robust/bankston_fork_limestone-to-sandy_shale-130")};
  TuneSettings settings;
  settings.kp_grid = {2000.0, 4000.0};
  settings.ki_grid = {250.0, 500.0};
  settings.kv_grid = {50.0};
  settings.refine_evaluations = 12;
  double grid_best = std::numeric_limits<double>::infinity();
  const TuneResult result =
      Tune(model, CasesOnTheModel(model, scenarios), settings, [&](const Evaluation& e, int count) {
        if (count <= 4) grid_best = std::min(grid_best, e.cost);
      });
  EXPECT_EQ(result.evaluations, 16);
  EXPECT_EQ(result.simulations, 48);
  EXPECT_LE(result.best.cost, grid_best);
  for (const CaseCost& c : result.best.cases) EXPECT_TRUE(c.meets_targets) << c.scenario;
}

// The acceptance, on the shipped grid (every rock at 20-130 rev/min, the hard-to-soft
// and soft-to-hard interfaces): the gains tune found for the scheduled kind meet every
// target; the thesis's controller and gains oscillate in the shales at low speed.
TEST(RobustGrid, TunedScheduledGainsMeetEveryTargetAndTheThesisDoesNot) {
  const model::DrillModel model = DeltaMine();
  const std::vector<sim::Scenario> grid = RobustGrid(model);
  ASSERT_EQ(grid.size(), 78u);
  const Gains tuned = GainsOf(Sample(model, "fig8-3-scheduled"));
  const Evaluation scheduled = Evaluate(model, grid, sim::ControllerKind::kScheduled, tuned, {}, 2);
  for (const CaseCost& c : scheduled.cases) {
    EXPECT_TRUE(c.meets_targets) << c.scenario << ": swing " << c.feed_ptp_psi << " psi, R/N off "
                                 << c.settled_error_in_per_rev << ", P_rot over " << c.prot_over_s;
  }
  const Evaluation thesis =
      Evaluate(model, grid, sim::ControllerKind::kThesis, GainsOf(grid.front()), {}, 2);
  int oscillating = 0;
  for (const CaseCost& c : thesis.cases) {
    if (c.scenario == "sandy_shale-30" || c.scenario == "lawson_shale-30" ||
        c.scenario == "sandy_shale-40") {
      EXPECT_GT(c.feed_ptp_psi, 500.0) << c.scenario;
      ++oscillating;
    }
  }
  EXPECT_EQ(oscillating, 3);
}

// The margins of the tuned scheduled loop are positive in every rock at every speed, and
// nearly the same everywhere the loop regulates R/N: the scheduling holds the loop gain.
TEST(RobustGrid, ScheduledMarginsAreUniform) {
  const model::DrillModel model = DeltaMine();
  const sim::Scenario scenario = Sample(model, "fig8-3-scheduled");
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -lowest;
  for (const auto& [rock, laws] : model.rocks) {
    for (double rpm = 20.0; rpm <= 130.0; rpm += 10.0) {
      const OperatingPoint point =
          FindOperatingPoint(model, rock, rpm, scenario.controller, scenario.plant);
      const Margins m =
          LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins();
      EXPECT_TRUE(m.stable) << rock << ' ' << rpm;
      if (point.mode != OperatingMode::kPenetrationPerRev) continue;
      EXPECT_GT(m.gain_margin_db, 3.0) << rock << ' ' << rpm;
      EXPECT_GT(m.phase_margin_deg, 45.0) << rock << ' ' << rpm;
      lowest = std::min(lowest, m.gain_margin_db);
      highest = std::max(highest, m.gain_margin_db);
    }
  }
  EXPECT_LT(highest - lowest, 3.0);
}

// The schedule's range covers the plants a re-fit can give (issue 16): with one rock both
// 3x faster and 0.15 steeper in W than the Delta Mine model (and known so), the scheduled
// loop needs a multiplier below the old 0.1 floor; held there it was unstable in that rock at
// every speed (gain margins -10.8 to -0.8 dB in Sandy Shale, -8.9 to -0.7 dB in Lawson
// Shale). Within the [0.02, 10] range every such plant's loop is stable with at least 3 dB
// of gain margin at 20-130 rev/min (3.2 dB measured, Sandy Shale at 20 rev/min, at the floor).
TEST(RobustGrid, ScheduleCoversARockFasterAndSteeperThanItsModel) {
  for (const char* rock : {"sandy_shale", "lawson_shale", "anvil_rock_sandstone",
                           "bankston_fork_limestone", "brereton_limestone"}) {
    model::DrillModel model = DeltaMine();
    model.rocks.at(rock).penetration_rate.K *= 3.0;
    model.rocks.at(rock).penetration_rate.x += 0.15;
    const sim::Scenario scenario = Sample(model, "fig8-3-scheduled");
    for (double rpm = 20.0; rpm <= 130.0; rpm += 10.0) {
      const OperatingPoint point =
          FindOperatingPoint(model, rock, rpm, scenario.controller, scenario.plant);
      if (point.mode != OperatingMode::kPenetrationPerRev) continue;
      const Margins m =
          LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins();
      EXPECT_TRUE(m.stable) << rock << ' ' << rpm;
      EXPECT_GT(m.gain_margin_db, 3.0) << rock << ' ' << rpm;
    }
  }
  // The old floor, for the record of why it moved.
  model::DrillModel model = DeltaMine();
  model.rocks.at("sandy_shale").penetration_rate.K *= 3.0;
  model.rocks.at("sandy_shale").penetration_rate.x += 0.15;
  sim::Scenario scenario = Sample(model, "fig8-3-scheduled");
  scenario.controller.schedule.min_scale = 0.1;
  const OperatingPoint point =
      FindOperatingPoint(model, "sandy_shale", 20.0, scenario.controller, scenario.plant);
  EXPECT_FALSE(
      LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins().stable);
}

// Strata feed-forward: the R/N peak after the Bankston Fork to Sandy Shale interface falls to
// 0.6 in/rev or below (feedback alone about 0.7), and the five layers take no more than 2 %
// longer.
TEST(FeedForward, CutsTheHardToSoftPeakWithoutLosingRate) {
  const model::DrillModel model = DeltaMine();
  for (const char* kind : {"scheduled", "thesis"}) {
    sim::Scenario feedback = Sample(model, "fig8-3-scheduled");
    sim::Scenario ahead = Sample(model, "fig8-3-feed-forward");
    if (std::string(kind) == "thesis") {
      feedback = Sample(model, "fig8-3");
      ahead.controller = feedback.controller;
      ahead.controller.feed_forward = Sample(model, "fig8-3-feed-forward").controller.feed_forward;
    }
    const sim::RunSummary without = sim::Summarize(sim::Simulate(model, feedback), feedback.strata);
    const sim::RunSummary with = sim::Summarize(sim::Simulate(model, ahead), ahead.strata);
    ASSERT_EQ(with.layers.at(1).rock_id, "sandy_shale");
    EXPECT_GT(without.layers.at(1).peak_rn_in_per_rev, 0.65) << kind;
    EXPECT_LE(with.layers.at(1).peak_rn_in_per_rev, 0.6) << kind;
    ASSERT_TRUE(with.reached_stop_depth && without.reached_stop_depth);
    EXPECT_LE(with.end_time_s, 1.02 * without.end_time_s) << kind;
  }
}

// A longer lead lowers the peak and costs rate (docs/control.md): with the scheduled loop,
// leads of 0.5, 0.8 and 1.2 s give peaks of 0.615, 0.530 and 0.504 in/rev and lose 0.5, 0.65
// and 1.03 % of the average rate (the run's time through the five layers against feedback
// alone's). The summary prints the peak to 3 decimals and the times to 0.1 s, so 0.002 in/rev
// and 0.15 % are allowed.
TEST(FeedForward, ALongerLeadLowersThePeakAndCostsRate) {
  const model::DrillModel model = DeltaMine();
  const double feedback_s = sim::Simulate(model, Sample(model, "fig8-3-scheduled")).end_time_s;
  const struct {
    double lead_s, peak_in_per_rev, rate_lost_percent;
  } cases[] = {{0.5, 0.615, 0.5}, {0.8, 0.530, 0.65}, {1.2, 0.504, 1.03}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.lead_s);
    sim::Scenario ahead = Sample(model, "fig8-3-feed-forward");
    ahead.controller.feed_forward.lead_s = c.lead_s;
    const sim::SimulationResult run = sim::Simulate(model, ahead);
    const sim::RunSummary summary = sim::Summarize(run, ahead.strata);
    EXPECT_NEAR(summary.layers.at(1).peak_rn_in_per_rev, c.peak_in_per_rev, 0.002);
    EXPECT_NEAR(100.0 * (1.0 - feedback_s / run.end_time_s), c.rate_lost_percent, 0.15);
  }
}

// Feed-forward from a column that is off by 0.05 ft either way still cuts the peak to 0.6
// in/rev when its depth margin covers the error, at no more than 3.5 % of rate.
TEST(FeedForward, ADepthMarginCoversAColumnThatIsOff) {
  const model::DrillModel model = DeltaMine();
  const sim::Scenario feedback = Sample(model, "fig8-3-scheduled");
  const double feedback_s = sim::Simulate(model, feedback).end_time_s;
  for (const double offset_ft : {-0.05, 0.05}) {
    sim::Scenario ahead = Sample(model, "fig8-3-feed-forward");
    ahead.controller.feed_forward.depth_margin_ft = 0.06;
    std::vector<model::Layer> layers = ahead.strata.layers();
    for (std::size_t i = 0; i < layers.size(); ++i) {
      if (i > 0) layers[i].top_ft += offset_ft;
      if (i + 1 < layers.size()) layers[i].bottom_ft += offset_ft;
    }
    ahead.known_strata = model::Strata(layers);
    const sim::SimulationResult run = sim::Simulate(model, ahead);
    const sim::RunSummary summary = sim::Summarize(run, ahead.strata);
    EXPECT_LE(summary.layers.at(1).peak_rn_in_per_rev, 0.6) << offset_ft;
    EXPECT_LE(run.end_time_s, 1.035 * feedback_s) << offset_ft;
  }
}

}  // namespace
}  // namespace drillkit::control

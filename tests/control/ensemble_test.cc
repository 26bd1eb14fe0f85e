#include "control/ensemble.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "model/model_file.h"
#include "sim/scenario_file.h"
#include "tests/test_support.h"

namespace drillkit::control {
namespace {

using ::testing::HasSubstr;

model::DrillModel DeltaMine() {
  return model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
}

sim::Scenario Sample(const model::DrillModel& model, const std::string& name) {
  return sim::ReadScenarioForModel(testing::SourcePath("samples/scenarios/" + name + ".json"),
                                   model);
}

void ExpectRange(const Range& r, double low, double high) {
  EXPECT_DOUBLE_EQ(r.low, low);
  EXPECT_DOUBLE_EQ(r.high, high);
}

TEST(PerturbRanges, DefaultsAreTheIssuesRanges) {
  const PerturbRanges r = ParsePerturbRanges("default", "--perturb");
  ExpectRange(r.k_factor, 0.3, 3.0);
  ExpectRange(r.x_shift, -0.15, 0.15);
  ExpectRange(r.y_shift, -0.15, 0.15);
  ExpectRange(r.feed_delay_s, 0.1, 0.4);
  ExpectRange(r.feed_tau_s, 0.15, 0.6);
  ExpectRange(r.rotary_wn_factor, 0.7, 1.3);
  EXPECT_FALSE(r.rotary_delay_s.has_value());
  EXPECT_FALSE(r.rpm.has_value());
}

TEST(PerturbRanges, ReadsEachKeyAndKeepsTheRest) {
  const PerturbRanges r = ParsePerturbRanges(
      "K=0.5:2,x=0.1,y=-0.05:0.2,rotary_wn=0.2,rotary_delay_s=0.1:0.3,rpm=20:130", "--perturb");
  ExpectRange(r.k_factor, 0.5, 2.0);
  ExpectRange(r.x_shift, -0.1, 0.1);
  ExpectRange(r.y_shift, -0.05, 0.2);
  ExpectRange(r.rotary_wn_factor, 0.8, 1.2);
  ASSERT_TRUE(r.rotary_delay_s && r.rpm);
  ExpectRange(*r.rotary_delay_s, 0.1, 0.3);
  ExpectRange(*r.rpm, 20.0, 130.0);
  ExpectRange(r.feed_delay_s, 0.1, 0.4);  // left out: the default
}

TEST(PerturbRanges, BadSpecificationsNameTheEntry) {
  const struct {
    const char* spec;
    const char* says;
  } cases[] = {
      {"K=0:3", "--perturb: K: expected factors LOW:HIGH with 0 < LOW <= HIGH"},
      {"K=3:0.3", "--perturb: K: expected factors LOW:HIGH, got '3:0.3'"},
      {"K=2", "--perturb: K: expected factors LOW:HIGH, got '2'"},
      {"x=-0.1", "--perturb: x: expected a shift S or LOW:HIGH, got '-0.1'"},
      {"x=0.1,x=0.2", "--perturb: x: expected each key once"},
      {"feed_delay_s=-0.1:0.2", "--perturb: feed_delay_s: expected delays LOW:HIGH in s with 0"},
      {"feed_tau_s=0:0.2", "--perturb: feed_tau_s: expected time constants"},
      {"rotary_wn=1.5", "--perturb: rotary_wn: expected a fraction F < 1"},
      {"rpm=abc:130", "--perturb: rpm: expected speeds LOW:HIGH in rev/min, got 'abc:130'"},
      {"z=1", "--perturb: 'z': expected one of K, x, y"},
      {"K", "--perturb: 'K': expected KEY=VALUE"},
      {"", "--perturb: the specification: expected KEY=VALUE entries"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.spec);
    try {
      ParsePerturbRanges(c.spec, "--perturb");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.says));
    }
  }
}

// Each draw lies within its ranges, the same seed draws the same plants, and a draw does not
// depend on how many are drawn; the two sets share no plant.
TEST(DrawEnsemble, DrawsWithinTheRangesReproduciblyAndDisjointly) {
  const model::DrillModel model = DeltaMine();
  const std::vector<sim::Scenario> scenarios = {Sample(model, "fig8-3"), Sample(model, "fig8-4")};
  PerturbRanges ranges;
  ranges.rpm = Range{20.0, 130.0};
  const auto tuning = DrawEnsemble(model, scenarios, ranges, 7, DrawSet::kTuning, 50);
  const auto again = DrawEnsemble(model, scenarios, ranges, 7, DrawSet::kTuning, 20);
  const auto reporting = DrawEnsemble(model, scenarios, ranges, 7, DrawSet::kReporting, 50);
  const auto other_seed = DrawEnsemble(model, scenarios, ranges, 8, DrawSet::kTuning, 1);
  ASSERT_EQ(tuning.size(), 50u);
  std::set<double> tuning_k;
  for (std::size_t i = 0; i < tuning.size(); ++i) {
    const TuneCase& c = tuning[i];
    const std::string prefix =
        "tune-" + std::to_string(i) + ": fig8-" + (i % 2 == 0 ? "3" : "4") + " at ";
    EXPECT_TRUE(c.scenario.name.starts_with(prefix)) << c.scenario.name;
    for (const auto& [rock_id, rock] : c.plant.rocks) {
      const model::PenetrationRateLaw& nominal = model.rocks.at(rock_id).penetration_rate;
      const double factor = rock.penetration_rate.K / nominal.K;
      EXPECT_GE(factor, 0.3 * (1 - 1e-12));
      EXPECT_LE(factor, 3.0 * (1 + 1e-12));
      EXPECT_LE(std::abs(rock.penetration_rate.x - nominal.x), 0.15 + 1e-12);
      EXPECT_LE(std::abs(rock.penetration_rate.y - nominal.y), 0.15 + 1e-12);
      tuning_k.insert(rock.penetration_rate.K);
    }
    EXPECT_GE(c.plant.feed_actuator.delay_s, 0.1);
    EXPECT_LE(c.plant.feed_actuator.delay_s, 0.4);
    EXPECT_GE(c.plant.feed_actuator.tau_s, 0.15);
    EXPECT_LE(c.plant.feed_actuator.tau_s, 0.6);
    const double wn = c.plant.rotary_actuator.wn_rad_per_s / model.rotary_actuator.wn_rad_per_s;
    EXPECT_GE(wn, 0.7 - 1e-12);
    EXPECT_LE(wn, 1.3 + 1e-12);
    const double rpm = c.scenario.schedule.initial_rpm();
    EXPECT_TRUE(rpm >= 20.0 && rpm <= 130.0 && rpm == std::round(rpm)) << rpm;
    EXPECT_TRUE(c.scenario.schedule.steps().empty());
    EXPECT_THAT(c.description, HasSubstr("feed delay "));
  }
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].plant.rocks.at("sandy_shale").penetration_rate.K,
              tuning[i].plant.rocks.at("sandy_shale").penetration_rate.K);
    EXPECT_EQ(again[i].plant.feed_actuator.delay_s, tuning[i].plant.feed_actuator.delay_s);
    EXPECT_EQ(again[i].description, tuning[i].description);
  }
  for (const TuneCase& c : reporting) {
    for (const auto& [rock_id, rock] : c.plant.rocks) {
      EXPECT_FALSE(tuning_k.contains(rock.penetration_rate.K)) << rock_id;
    }
    EXPECT_TRUE(c.scenario.name.starts_with("report-")) << c.scenario.name;
  }
  EXPECT_NE(other_seed[0].plant.feed_actuator.delay_s, tuning[0].plant.feed_actuator.delay_s);
}

// The draws have the distributions the ranges say: over 4000 plants, the share of K factors
// below 1 is ln(1/0.3) / ln(10) = 0.523 (log-uniform), the mean x shift 0 and the mean feed
// delay 0.25 s (uniform). A binomial share of 20000 draws (five rocks) has a standard
// deviation of 0.0035 and a mean shift one of 0.0006; the tolerances are five of them.
TEST(DrawEnsemble, DrawsTheStatedDistributions) {
  const model::DrillModel model = DeltaMine();
  const std::vector<sim::Scenario> scenarios = {Sample(model, "fig8-3")};
  const auto cases = DrawEnsemble(model, scenarios, {}, 1, DrawSet::kTuning, 4000);
  double below = 0.0, shift = 0.0, delay_s = 0.0, rocks = 0.0;
  for (const TuneCase& c : cases) {
    for (const auto& [rock_id, rock] : c.plant.rocks) {
      const model::PenetrationRateLaw& nominal = model.rocks.at(rock_id).penetration_rate;
      below += rock.penetration_rate.K < nominal.K ? 1.0 : 0.0;
      shift += rock.penetration_rate.x - nominal.x;
      rocks += 1.0;
    }
    delay_s += c.plant.feed_actuator.delay_s / static_cast<double>(cases.size());
  }
  EXPECT_NEAR(below / rocks, std::log(1.0 / 0.3) / std::log(10.0), 5 * 0.0035);
  EXPECT_NEAR(shift / rocks, 0.0, 5 * 0.0006);
  // Uniform on [0.1, 0.4]: standard deviation 0.0866 s, of a mean of 4000 0.0014 s.
  EXPECT_NEAR(delay_s, 0.25, 5 * 0.0014);
}

// Issue 16's acceptance, out-of-sample: 200 plants drawn by seed 1's reporting set (K x0.3 to
// x3, x and y +-0.15 per rock, feed delay 0.1-0.4 s, feed tau 0.15-0.6 s, rotary wn +-30 %),
// each at a speed drawn in 20-130 rev/min, through the chapter 8 column's four interfaces.
// The shipped scheduled gains (tuned on the 78-scenario grid on the model, never on these
// plants) meet every target in at least 97 % of the runs: 195 of 200 measured. The five
// misses lose 5.3-8.4 % of the rate at 85-126 rev/min with feed delays of 0.32-0.39 s (one
// also settles 0.022 in/rev off the preset). The thesis's controller and gains on the same
// plants meet them in 8 (4 %).
TEST(Ensemble, ScheduledGainsMeetTheTargetsOnPlantsTheyWereNotTunedOn) {
  const model::DrillModel model = DeltaMine();
  PerturbRanges ranges;
  ranges.rpm = Range{20.0, 130.0};
  const std::vector<TuneCase> plants =
      DrawEnsemble(model, {Sample(model, "fig8-3")}, ranges, 1, DrawSet::kReporting, 200);
  const sim::LoopSettings& tuned = Sample(model, "fig8-3-scheduled").controller.rn_loop;
  const Evaluation scheduled = Evaluator(model, plants, sim::ControllerKind::kScheduled, {},
                                         2)({tuned.kp, tuned.ki, tuned.kv});
  const Evaluation thesis =
      Evaluator(model, plants, sim::ControllerKind::kThesis, {}, 2)({4000.0, 500.0, 50.0});
  int meeting = 0, thesis_meeting = 0;
  for (std::size_t i = 0; i < plants.size(); ++i) {
    const CaseCost& c = scheduled.cases[i];
    meeting += c.meets_targets ? 1 : 0;
    thesis_meeting += thesis.cases[i].meets_targets ? 1 : 0;
    EXPECT_LE(c.stall_s, 1.0) << c.scenario;
    if (!c.meets_targets) {
      EXPECT_EQ(MissedTargets(c).back().target, "rate lost") << c.scenario;
      EXPECT_GT(plants[i].plant.feed_actuator.delay_s, 0.3) << c.scenario;
    }
  }
  EXPECT_GE(meeting, 194);  // 97 %
  EXPECT_EQ(meeting, 195);
  EXPECT_EQ(thesis_meeting, 8);
}

}  // namespace
}  // namespace drillkit::control

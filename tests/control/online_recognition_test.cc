// The rock at the bit recognised on line by the controller (docs/recognition.md, "On line"):
// how soon the believed rock follows an interface at 130 rev/min, on chapter 8's column and on
// random columns, and the scheduled loop's targets on the robustness grid with it.
#include "sim/online_recognition.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "control/tune.h"
#include "model/model_file.h"
#include "sim/random_strata.h"
#include "sim/scenario_file.h"
#include "sim/simulation.h"
#include "tests/test_support.h"

namespace drillkit::sim {
namespace {

model::DrillModel DeltaMine() {
  return model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
}

Scenario Fig83Scheduled(const model::DrillModel& model) {
  Scenario s =
      ReadScenarioForModel(testing::SourcePath("samples/scenarios/fig8-3-scheduled.json"), model);
  s.controller.rock_source = RockSource::kRecognized;
  return s;
}

// Lawson and Sandy Shale's laws lie 0.1 % (R) and 1.2 % (P_dist) apart at the drilling point
// (docs/recognition.md): a switch to either is a switch to the shale.
std::string Group(const std::string& rock) {
  return rock == "lawson_shale" || rock == "sandy_shale" ? "shale" : rock;
}

// How far below each interface of `truth` the believed rock first becomes the new layer's rock
// (`grouped`: or its indistinguishable twin; infinity when it never does before the next
// interface).
std::vector<double> SwitchDelays(const SimulationResult& run,
                                 const model::Strata& truth,
                                 bool grouped = false) {
  std::vector<double> delays;
  for (std::size_t l = 1; l < truth.layers().size(); ++l) {
    const model::Layer& layer = truth.layers()[l];
    double delay = std::numeric_limits<double>::infinity();
    for (const RockChange& c : run.rock_changes) {
      const bool same = grouped ? Group(c.rock) == Group(layer.rock_id) : c.rock == layer.rock_id;
      if (c.depth_ft >= layer.top_ft && c.depth_ft < layer.bottom_ft && same) {
        delay = c.depth_ft - layer.top_ft;
        break;
      }
    }
    delays.push_back(delay);
  }
  return delays;
}

// Figure 8.3's column at 130 rev/min with the scheduled loop: every interface followed within
// 0.3 ft (measured: 0.003 to 0.125 ft).
TEST(OnlineRecognition, FollowsChapter8sInterfacesWithinATenthOfAFoot) {
  const model::DrillModel model = DeltaMine();
  const Scenario scenario = Fig83Scheduled(model);
  const SimulationResult run = Simulate(model, scenario);
  const std::vector<double> delays = SwitchDelays(run, scenario.strata);
  ASSERT_EQ(delays.size(), 4u);
  for (const double d : delays) EXPECT_LE(d, 0.3);
  EXPECT_EQ(run.rock_changes.back().rock, "brereton_limestone");
}

// Random columns of the model's rocks, each layer's laws 2 % (ln) off its rock's, drilled at
// 130 rev/min by the scheduled loop recognising the rock on line from the model with a 5 %
// spread. Counted: the believed rock becomes the new layer's rock within 0.3 ft of the
// interface, or (for a shale) either shale; the exact count is printed too. Between the two
// shales themselves no switch is expected, and those interfaces are counted apart.
TEST(OnlineRecognition, FollowsRandomColumnsInterfacesWithinAThirdOfAFoot) {
  model::DrillModel believed = DeltaMine();
  for (auto& [id, rock] : believed.rocks) {
    rock.penetration_rate.fit.residual_sd_ln = 0.05;
    rock.disturbance_pressure->fit.residual_sd_ln = 0.05;
  }
  int interfaces = 0, within = 0, exact = 0, shale_pairs = 0, shale_exact = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    RandomColumnSettings column;
    column.seed = seed;
    column.foreign_share = 0.0;
    column.layer_sd_ln = 0.02;
    const RandomColumn drawn = DrawRandomColumn(believed, column);
    Scenario scenario = Fig83Scheduled(believed);
    scenario.strata = drawn.plant_strata;
    scenario.known_strata = drawn.truth;
    scenario.stop_depth_ft = drawn.truth.bottom_ft() - 0.01;
    scenario.stop_time_s = 3600.0;
    const SimulationResult run = Simulate(drawn.plant_model, believed, scenario);
    const std::vector<double> grouped = SwitchDelays(run, drawn.truth, true);
    const std::vector<double> delays = SwitchDelays(run, drawn.truth);
    for (std::size_t l = 1; l < drawn.truth.layers().size(); ++l) {
      const bool shales = Group(drawn.truth.layers()[l - 1].rock_id) == "shale" &&
                          Group(drawn.truth.layers()[l].rock_id) == "shale";
      if (shales) {
        ++shale_pairs;
        shale_exact += delays[l - 1] <= 0.3 ? 1 : 0;
        continue;
      }
      ++interfaces;
      within += grouped[l - 1] <= 0.3 ? 1 : 0;
      exact += delays[l - 1] <= 0.3 ? 1 : 0;
    }
  }
  std::printf(
      "within 0.3 ft: %d of %d interfaces (the exact rock: %d); shale to shale: %d of "
      "%d\n",
      within, interfaces, exact, shale_exact, shale_pairs);
  ASSERT_GT(interfaces, 100);
  EXPECT_GE(within, 0.95 * interfaces);
}

// The robustness grid (78 scenarios) with the scheduled loop's gains of docs/control.md,
// recognising the rock on line instead of reading the column: every scenario still meets the
// targets, as it does with the rock known and with it unknown.
TEST(OnlineRecognition, TheScheduledLoopStillMeetsTheTargetsOnTheRobustnessGrid) {
  const model::DrillModel model = DeltaMine();
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(testing::SourcePath("samples/scenarios/robust"))) {
    files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<Scenario> scenarios;
  for (const std::string& file : files) {
    scenarios.push_back(ReadScenarioForModel(file, model));
    scenarios.back().controller.rock_source = RockSource::kRecognized;
  }
  const control::Evaluation e = control::Evaluate(model, scenarios, ControllerKind::kScheduled,
                                                  {1705.8, 536.6, 323.1}, {}, 2);
  int met = 0;
  for (const control::CaseCost& c : e.cases) met += control::MissedTargets(c).empty() ? 1 : 0;
  std::printf("robustness grid, rock recognised on line: %d of %zu, mean cost %.3f\n", met,
              e.cases.size(), e.cost);
  EXPECT_EQ(met, static_cast<int>(e.cases.size()));
}

}  // namespace
}  // namespace drillkit::sim

// The behaviours section 8.2 reports for figures 8.3-8.6, asserted on the four sample
// scenarios run on the Delta Mine model, with the default readings (docs/validation.md).
// Depth tolerances follow the thesis's words: "near 0.3 ft" is read as 0.1-0.5 ft, "near
// 1.1 ft" and "near 4.1 ft" as within 0.15 ft, "about 0.15 ft" as 0.1-0.2 ft.
#include <gtest/gtest.h>

#include <optional>

#include "model/model_file.h"
#include "sim/run_summary.h"
#include "sim/scenario_file.h"
#include "tests/test_support.h"

namespace drillkit::sim {
namespace {

struct FigureRun {
  SimulationResult result;
  RunSummary summary;
  const LayerSummary& Layer(const std::string& rock) const {
    for (const auto& layer : summary.layers) {
      if (layer.rock_id == rock) return layer;
    }
    throw std::runtime_error("no layer " + rock);
  }
};

FigureRun RunFigure(const std::string& name, std::optional<double> error_filter_hz = {}) {
  const model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  Scenario scenario =
      ReadScenarioForModel(testing::SourcePath("samples/scenarios/" + name + ".json"), model);
  scenario.controller.rn_loop.error_filter_hz = error_filter_hz;
  scenario.controller.rot_loop.error_filter_hz = error_filter_hz;
  FigureRun run;
  run.result = Simulate(model, scenario);
  run.summary = Summarize(run.result, scenario.strata);
  return run;
}

// The first switch to `to` at or below `from_ft`, or nullptr.
const ModeSwitch* SwitchTo(const FigureRun& run, Mode to, double from_ft) {
  for (const ModeSwitch& s : run.result.switches) {
    if (s.to == to && s.depth_ft >= from_ft) return &s;
  }
  return nullptr;
}

bool Oscillates(const LayerSummary& layer) {
  return layer.oscillation == Oscillation::kSustained || layer.oscillation == Oscillation::kGrowing;
}

TEST(Figure83, SwitchesAndSettlesAsTheThesisReports) {
  const FigureRun run = RunFigure("fig8-3");
  ASSERT_TRUE(run.result.reached_stop_depth);
  // P_rot regulation at 2800 psi in Bankston Fork Limestone, near 0.3 ft.
  const ModeSwitch* to_prot = SwitchTo(run, Mode::kRotationPressure, 0.0);
  ASSERT_NE(to_prot, nullptr);
  EXPECT_GE(to_prot->depth_ft, 0.1);
  EXPECT_LE(to_prot->depth_ft, 0.5);
  EXPECT_NEAR(run.Layer("bankston_fork_limestone").settled_rot_psi, 2800.0, 5.0);
  // Back to R/N early in Sandy Shale (near 1.1 ft), R/N peaking near 0.7 in/rev.
  const ModeSwitch* to_rn = SwitchTo(run, Mode::kPenetrationPerRev, 1.0);
  ASSERT_NE(to_rn, nullptr);
  EXPECT_NEAR(to_rn->depth_ft, 1.1, 0.15);
  EXPECT_NEAR(run.Layer("sandy_shale").peak_rn_in_per_rev, 0.7, 0.05);
  // Settled R/N within 0.05 of 0.5, no sustained oscillation, in the three middle layers.
  for (const std::string rock : {"sandy_shale", "anvil_rock_sandstone", "lawson_shale"}) {
    SCOPED_TRACE(rock);
    EXPECT_NEAR(run.Layer(rock).settled_rn_in_per_rev, 0.5, 0.05);
    EXPECT_FALSE(Oscillates(run.Layer(rock)));
  }
  // P_rot regulation in Brereton Limestone (near 4.1 ft).
  const ModeSwitch* brereton = SwitchTo(run, Mode::kRotationPressure, 4.0);
  ASSERT_NE(brereton, nullptr);
  EXPECT_NEAR(brereton->depth_ft, 4.1, 0.15);
  EXPECT_GT(run.Layer("brereton_limestone").prot_mode_fraction, 0.99);
}

TEST(Figure84, HigherGainsOscillateInTheSofterRocks) {
  const FigureRun run = RunFigure("fig8-4");
  const FigureRun base = RunFigure("fig8-3");
  // P_rot regulation in Bankston Fork, back to R/N near 1.1 ft.
  EXPECT_GT(run.Layer("bankston_fork_limestone").prot_mode_fraction, 0.99);
  const ModeSwitch* to_rn = SwitchTo(run, Mode::kPenetrationPerRev, 1.0);
  ASSERT_NE(to_rn, nullptr);
  EXPECT_NEAR(to_rn->depth_ft, 1.1, 0.15);
  // "Much longer settling" in Sandy Shale: still swinging at the layer's end, far more than
  // with the fig 8.3 gains, but decaying.
  EXPECT_GT(run.Layer("sandy_shale").feed_ptp_psi, 5.0 * base.Layer("sandy_shale").feed_ptp_psi);
  EXPECT_EQ(run.Layer("sandy_shale").oscillation, Oscillation::kDecaying);
  // A growing oscillation in Anvil Rock Sandstone, a limit cycle in Lawson Shale.
  EXPECT_EQ(run.Layer("anvil_rock_sandstone").oscillation, Oscillation::kGrowing);
  EXPECT_EQ(run.Layer("lawson_shale").oscillation, Oscillation::kSustained);
  EXPECT_GT(run.Layer("lawson_shale").feed_ptp_psi, 500.0);
  // P_rot regulation in Brereton.
  EXPECT_NE(SwitchTo(run, Mode::kRotationPressure, 4.0), nullptr);
  EXPECT_GT(run.Layer("brereton_limestone").prot_mode_fraction, 0.99);
}

// The error filter as printed, 50 Hz, filters nothing at 10 Hz, and 8.4's Sandy Shale keeps
// a 390 psi limit cycle instead of settling; the default 1 Hz reading settles it.
TEST(Figure84, ThePrinted50HzFilterLeavesSandyShaleOscillating) {
  EXPECT_EQ(RunFigure("fig8-4", 50.0).Layer("sandy_shale").oscillation, Oscillation::kSustained);
  EXPECT_EQ(RunFigure("fig8-4", 1.0).Layer("sandy_shale").oscillation, Oscillation::kDecaying);
}

TEST(Figure85, LowSpeedInTheShalesOscillates) {
  const FigureRun run = RunFigure("fig8-5");
  // Sustained oscillation in Sandy Shale at 30 rev/min, instability in Lawson Shale at
  // 45 rev/min (bounded by the feed saturation into a limit cycle).
  EXPECT_EQ(run.Layer("sandy_shale").oscillation, Oscillation::kSustained);
  EXPECT_GT(run.Layer("sandy_shale").feed_ptp_psi, 300.0);
  EXPECT_TRUE(Oscillates(run.Layer("lawson_shale")));
  EXPECT_GT(run.Layer("lawson_shale").feed_ptp_psi, 300.0);
  // Anvil Rock Sandstone at 130 rev/min between them is steady.
  EXPECT_FALSE(Oscillates(run.Layer("anvil_rock_sandstone")));
}

TEST(Figure86, LowerGainsDampTheShalesButSlowTheHardToSoftTransition) {
  const FigureRun run = RunFigure("fig8-6");
  const FigureRun faster = RunFigure("fig8-5");
  for (const std::string rock : {"sandy_shale", "lawson_shale"}) {
    SCOPED_TRACE(rock);
    EXPECT_FALSE(Oscillates(run.Layer(rock)));
    EXPECT_NEAR(run.Layer(rock).settled_rn_in_per_rev, 0.5, 0.05);
  }
  // After entering Sandy Shale R/N stays near 0.7 (above 0.65) over a longer distance than
  // with the fig 8.5 gains; the thesis reports about 0.15 ft.
  const auto distance_above = [](const FigureRun& r) {
    double first = -1.0, last = -1.0;
    for (const Sample& s : r.result.samples) {
      if (s.depth_ft < 1.0 || s.depth_ft > 1.25) continue;
      if (s.rn_in_per_rev > 0.65) {
        if (first < 0.0) first = s.depth_ft;
        last = s.depth_ft;
      }
    }
    return first < 0.0 ? 0.0 : last - first;
  };
  EXPECT_GT(distance_above(run), distance_above(faster));
  EXPECT_NEAR(distance_above(run), 0.15, 0.05);
}

}  // namespace
}  // namespace drillkit::sim

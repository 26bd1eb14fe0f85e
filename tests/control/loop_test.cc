#include "control/loop.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "model/model_file.h"
#include "sim/run_summary.h"
#include "sim/scenario_file.h"
#include "tests/test_support.h"

namespace drillkit::control {
namespace {

model::DrillModel DeltaMine() {
  return model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
}

sim::Scenario Figure(const model::DrillModel& model, const std::string& name) {
  return sim::ReadScenarioForModel(testing::SourcePath("samples/scenarios/" + name + ".json"),
                                   model);
}

Margins MarginsAt(const model::DrillModel& model,
                  const sim::Scenario& scenario,
                  const std::string& rock,
                  double rpm) {
  const OperatingPoint point =
      FindOperatingPoint(model, rock, rpm, scenario.controller, scenario.plant);
  return LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins();
}

double SpectralRadius(const Eigen::MatrixXd& a) {
  return a.eigenvalues().cwiseAbs().maxCoeff();
}

// The operating point holds the active preset, and its linearisation is eq. 5.2's
// derivative with the droop of eqs. 5.9 and 6.3 solved in: dN/dW = -k a b W^(b-1) / (1 + k c1),
// d(R/N)/dW = (R/N) (x / W + (y - 1) dN/dW / N), of which -(R/N) dN/dW / N is immediate.
TEST(OperatingPoint, HoldsThePresetAndLinearisesInClosedForm) {
  const model::DrillModel model = DeltaMine();
  const sim::Scenario scenario = Figure(model, "fig8-3");
  const OperatingPoint p =
      FindOperatingPoint(model, "sandy_shale", 80.0, scenario.controller, scenario.plant);
  ASSERT_EQ(p.mode, OperatingMode::kPenetrationPerRev);
  EXPECT_NEAR(p.rn_in_per_rev, 0.5, 1e-9);
  const model::Rock& rock = model.RockById("sandy_shale");
  const double w = p.feed_psi;
  const double k = model.rotary_droop.rpm_per_psi;
  const double dn_dw = -k * rock.disturbance_pressure->a * rock.disturbance_pressure->b *
                       std::pow(w, rock.disturbance_pressure->b - 1.0) /
                       (1.0 + k * model.rotation_friction.per_rpm_psi);
  const double x = rock.penetration_rate.x;
  const double y = rock.penetration_rate.y;
  const double n = p.speed_rpm;
  // Central differences of step 1e-4 W: relative error of order 1e-8.
  EXPECT_NEAR(p.lagged_per_psi, 0.5 * (x / w + y * dn_dw / n), 1e-7 * 0.5 * x / w);
  EXPECT_NEAR(p.direct_per_psi, -0.5 * dn_dw / n, 1e-6 * std::abs(0.5 * dn_dw / n));

  const OperatingPoint hard = FindOperatingPoint(model, "bankston_fork_limestone", 130.0,
                                                 scenario.controller, scenario.plant);
  ASSERT_EQ(hard.mode, OperatingMode::kRotationPressure);
  EXPECT_NEAR(hard.rot_psi, 2800.0, 1e-6);
  const OperatingPoint slow = FindOperatingPoint(model, "bankston_fork_limestone", 20.0,
                                                 scenario.controller, scenario.plant);
  EXPECT_EQ(slow.mode, OperatingMode::kFeedSaturated);
  EXPECT_TRUE(
      LinearLoop(model, slow, scenario.controller, scenario.plant).ComputeMargins().open_loop);
}

// Two independent computations agree: the gain margin read off the frequency response, put
// into the gains, brings the closed loop's largest pole onto the unit circle.
TEST(LinearLoop, GainMarginPutsThePolesOnTheUnitCircle) {
  const model::DrillModel model = DeltaMine();
  for (const char* name : {"fig8-3", "fig8-4", "fig8-6"}) {
    const sim::Scenario scenario = Figure(model, name);
    for (const char* rock : {"sandy_shale", "anvil_rock_sandstone", "lawson_shale"}) {
      for (const double rpm : {30.0, 130.0}) {
        const OperatingPoint point =
            FindOperatingPoint(model, rock, rpm, scenario.controller, scenario.plant);
        const Margins m =
            LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins();
        EXPECT_EQ(m.stable, m.gain_margin_db > 0.0) << name << ' ' << rock << ' ' << rpm;
        EXPECT_EQ(m.stable, m.phase_margin_deg > 0.0) << name << ' ' << rock << ' ' << rpm;
        sim::ControllerSettings boundary = scenario.controller;
        const double factor = std::pow(10.0, m.gain_margin_db / 20.0);
        boundary.rn_loop.kp *= factor;
        boundary.rn_loop.ki *= factor;
        boundary.rn_loop.kv *= factor;
        const double radius =
            SpectralRadius(LinearLoop(model, point, boundary, scenario.plant).ClosedLoop());
        // The crossing is interpolated on a 20000-point grid: 1e-3 of the radius.
        EXPECT_NEAR(radius, 1.0, 1e-3) << name << ' ' << rock << ' ' << rpm;
      }
    }
  }
}

// Doubling every gain takes 20 log10 2 = 6.02 dB off the gain margin (linearity).
TEST(LinearLoop, DoublingTheGainsTakesSixDecibels) {
  const model::DrillModel model = DeltaMine();
  const sim::Scenario scenario = Figure(model, "fig8-3");
  const OperatingPoint point =
      FindOperatingPoint(model, "anvil_rock_sandstone", 100.0, scenario.controller, scenario.plant);
  sim::ControllerSettings doubled = scenario.controller;
  doubled.rn_loop.kp *= 2.0;
  doubled.rn_loop.ki *= 2.0;
  doubled.rn_loop.kv *= 2.0;
  const double base =
      LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins().gain_margin_db;
  const double twice =
      LinearLoop(model, point, doubled, scenario.plant).ComputeMargins().gain_margin_db;
  EXPECT_NEAR(base - twice, 20.0 * std::log10(2.0), 1e-3);
}

// A whole extra sample of actuator delay costs the loop 360 T f_c degrees at its gain
// crossover f_c; the delay margin says how much delay is left.
TEST(LinearLoop, DelayMarginIsTheDelayThatDestabilises) {
  model::DrillModel model = DeltaMine();
  const sim::Scenario scenario = Figure(model, "fig8-6");
  const OperatingPoint point =
      FindOperatingPoint(model, "anvil_rock_sandstone", 100.0, scenario.controller, scenario.plant);
  const Margins m = LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins();
  ASSERT_GT(m.delay_margin_s, 0.1);
  model.feed_actuator.delay_s += m.delay_margin_s - 0.01;
  EXPECT_TRUE(
      LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins().stable);
  model.feed_actuator.delay_s += 0.02;
  EXPECT_FALSE(
      LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins().stable);
}

// The margins predict the simulator on the chapter 8 runs: each layer the simulator finds
// settled has a positive margin, each that oscillates on (sustained or growing) a negative
// one; with 8.5's speeds read in each shale.
TEST(LinearLoop, MarginsPredictTheChapterEightRuns) {
  const model::DrillModel model = DeltaMine();
  struct Case {
    const char* figure;
    const char* rock;
    double rpm;
  };
  for (const Case c :
       {Case{"fig8-3", "sandy_shale", 130.0}, Case{"fig8-3", "anvil_rock_sandstone", 130.0},
        Case{"fig8-3", "lawson_shale", 130.0}, Case{"fig8-4", "anvil_rock_sandstone", 130.0},
        Case{"fig8-4", "lawson_shale", 130.0}, Case{"fig8-4", "sandy_shale", 130.0},
        Case{"fig8-5", "sandy_shale", 30.0}, Case{"fig8-5", "lawson_shale", 45.0},
        Case{"fig8-6", "sandy_shale", 30.0}, Case{"fig8-6", "lawson_shale", 45.0}}) {
    const sim::Scenario scenario = Figure(model, c.figure);
    const sim::RunSummary summary = sim::Summarize(sim::Simulate(model, scenario), scenario.strata);
    const sim::LayerSummary* layer = nullptr;
    for (const sim::LayerSummary& l : summary.layers) {
      if (l.rock_id == c.rock) layer = &l;
    }
    ASSERT_NE(layer, nullptr);
    const bool oscillates = layer->oscillation == sim::Oscillation::kSustained ||
                            layer->oscillation == sim::Oscillation::kGrowing;
    const Margins m = MarginsAt(model, scenario, c.rock, c.rpm);
    EXPECT_EQ(m.gain_margin_db < 0.0, oscillates)
        << c.figure << ' ' << c.rock << ": margin " << m.gain_margin_db << " dB, simulator "
        << sim::OscillationName(layer->oscillation);
  }
}

}  // namespace
}  // namespace drillkit::control

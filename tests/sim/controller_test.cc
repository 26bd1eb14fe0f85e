#include "sim/controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"

namespace drillkit::sim {
namespace {

// Section 8.2's gains, with its printed 50 Hz error filter, which at 10 Hz passes the error
// through (e^-31 of memory per sample), so each Update is one closed-form step.
ControllerSettings Thesis() {
  ControllerSettings s;
  s.rn_loop = {4000.0, 500.0, 50.0, 50.0};
  s.rot_loop = {0.05, 0.1, 0.0, 50.0};
  return s;
}

// The error filter in force: the loop's own cutoff, or 1 Hz for the thesis's controller (the
// reading that reproduces section 8.2) and none (50 Hz) for the scheduled kinds.
TEST(ErrorFilterHz, TheLoopsOwnOrItsKindsDefault) {
  LoopSettings loop;
  EXPECT_EQ(ErrorFilterHz(loop, ControllerKind::kThesis), 1.0);
  EXPECT_EQ(ErrorFilterHz(loop, ControllerKind::kScheduled), 50.0);
  EXPECT_EQ(ErrorFilterHz(loop, ControllerKind::kAdaptive), 50.0);
  loop.error_filter_hz = 20.0;
  EXPECT_EQ(ErrorFilterHz(loop, ControllerKind::kThesis), 20.0);
  EXPECT_EQ(ErrorFilterHz(loop, ControllerKind::kScheduled), 20.0);
}

// Section 7.2.4, case by case.
TEST(NextMode, RnToProtOnlyWhenRnBelowPresetAndProtAboveMax) {
  const ControllerSettings s = Thesis();
  const Mode rn = Mode::kPenetrationPerRev;
  EXPECT_EQ(NextMode(rn, 0.4, 3300.0, s), Mode::kRotationPressure);
  EXPECT_EQ(NextMode(rn, 0.4, 3200.0, s), rn);  // not above the maximum
  EXPECT_EQ(NextMode(rn, 0.4, 3000.0, s), rn);
  // Both above their maxima: stay in R/N and bring R/N down first.
  EXPECT_EQ(NextMode(rn, 0.55, 3300.0, s), rn);
  EXPECT_EQ(NextMode(rn, 0.5, 3300.0, s), rn);  // not below the preset
}

TEST(NextMode, ProtToRnOnlyAbovePresetPlusHysteresis) {
  const ControllerSettings s = Thesis();
  const Mode prot = Mode::kRotationPressure;
  EXPECT_EQ(NextMode(prot, 0.61, 2800.0, s), Mode::kPenetrationPerRev);
  EXPECT_EQ(NextMode(prot, 0.6, 2800.0, s), prot);  // epsilon = 0.1: needs > 0.6
  EXPECT_EQ(NextMode(prot, 0.55, 2800.0, s), prot);
  EXPECT_EQ(NextMode(prot, 0.3, 3400.0, s), prot);  // high P_rot keeps P_rot mode
  ControllerSettings no_hysteresis = s;
  no_hysteresis.rn_hysteresis_in_per_rev = 0.0;
  EXPECT_EQ(NextMode(prot, 0.51, 2800.0, no_hysteresis), Mode::kPenetrationPerRev);
}

// With the error filter far above 10 Hz (as the thesis's 50 Hz is), one sample of PI on an
// error e gives Kp e + Ki e (per sample) on top of the preload, less the minor loop.
TEST(Controller, FirstSampleIsProportionalPlusIntegral) {
  ControllerSettings s = Thesis();
  s.rn_loop.kv = 0.0;
  s.computation_delay_samples = 0;
  const Controller controller(s);
  ControllerState state = controller.Initial(1000.0, {0.4, 2000.0});
  const double demand = controller.Update(state, {0.4, 2000.0});
  const double e = 0.1;
  const double kept = std::exp(-2.0 * std::acos(-1.0) * 50.0 * 0.1);  // filter memory
  const double filtered = kept * e + (1.0 - kept) * e;
  EXPECT_NEAR(demand, 1000.0 + 4000.0 * filtered + 500.0 * filtered, 1e-9);
  EXPECT_EQ(state.mode, Mode::kPenetrationPerRev);
}

TEST(Controller, IntegralPerSecondScalesWithThePeriod) {
  ControllerSettings s = Thesis();
  s.rn_loop.kv = 0.0;
  s.rn_loop.kp = 0.0;
  s.integral_gain = IntegralGain::kPerSecond;
  s.computation_delay_samples = 0;
  const Controller controller(s);
  ControllerState state = controller.Initial(1000.0, {0.4, 2000.0});
  EXPECT_NEAR(controller.Update(state, {0.4, 2000.0}), 1000.0 + 500.0 * 0.1 * 0.1, 1e-9);
}

TEST(Controller, ComputationDelayHoldsTheOutputOneSample) {
  ControllerSettings s = Thesis();
  s.computation_delay_samples = 1;
  const Controller controller(s);
  ControllerState state = controller.Initial(1000.0, {0.4, 2000.0});
  EXPECT_DOUBLE_EQ(controller.Update(state, {0.4, 2000.0}), 1000.0);
  const double computed = state.demand_psi;
  EXPECT_GT(computed, 1000.0);
  EXPECT_DOUBLE_EQ(controller.Update(state, {0.4, 2000.0}), computed);
}

// Anti-windup: held at the 3000 psi maximum with a positive error for a long time, the
// integral does not grow, so the demand leaves the limit as soon as the error turns.
TEST(Controller, NoWindupAtTheFeedMaximum) {
  ControllerSettings s = Thesis();
  s.computation_delay_samples = 0;
  s.rn_loop.kv = 0.0;
  const Controller controller(s);
  ControllerState state = controller.Initial(2500.0, {0.1, 2000.0});
  for (int k = 0; k < 600; ++k) EXPECT_LE(controller.Update(state, {0.1, 2000.0}), 3000.0);
  EXPECT_DOUBLE_EQ(state.demand_psi, 3000.0);
  EXPECT_LE(state.rn.integral_psi, 3000.0 + 4000.0 * 0.4);
  // The error turns negative (R/N 0.6 > preset 0.5): the demand drops below the limit at once.
  const double after = controller.Update(state, {0.6, 2000.0});
  EXPECT_LT(after, 3000.0);
}

TEST(Controller, NoWindupAtTheFeedMinimum) {
  ControllerSettings s = Thesis();
  s.computation_delay_samples = 0;
  s.rn_loop.kv = 0.0;
  const Controller controller(s);
  ControllerState state = controller.Initial(100.0, {2.0, 500.0});
  for (int k = 0; k < 600; ++k) controller.Update(state, {2.0, 500.0});
  EXPECT_DOUBLE_EQ(state.demand_psi, 0.0);
  EXPECT_GT(controller.Update(state, {0.3, 500.0}), 0.0);
}

// Bumpless: on a switch the new loop is preloaded so the demand carries over, and the
// following sample moves only by the new loop's own action.
TEST(Controller, SwitchToProtIsBumpless) {
  ControllerSettings s = Thesis();
  s.computation_delay_samples = 0;
  const Controller controller(s);
  ControllerState state = controller.Initial(2500.0, {0.4, 3000.0});
  controller.Update(state, {0.4, 3000.0});
  const double before = state.demand_psi;
  // R/N below its preset and P_rot above 3200: switch.
  const double at_switch = controller.Update(state, {0.4, 3300.0});
  EXPECT_TRUE(state.switched);
  EXPECT_EQ(state.mode, Mode::kRotationPressure);
  // The P_rot loop's own action in the switching sample is Ki e = 0.1 * (2800 - 3300) = -50.
  EXPECT_NEAR(at_switch, before + 0.1 * (2800.0 - 3300.0), 1e-6);
}

TEST(Controller, SwitchBackToRnIsBumpless) {
  ControllerSettings s = Thesis();
  s.computation_delay_samples = 0;
  s.rn_loop.kv = 0.0;
  const Controller controller(s);
  ControllerState state = controller.Initial(2500.0, {0.4, 3000.0});
  controller.Update(state, {0.4, 3300.0});
  ASSERT_EQ(state.mode, Mode::kRotationPressure);
  const double before = state.demand_psi;
  const double at_switch = controller.Update(state, {0.7, 3000.0});
  EXPECT_EQ(state.mode, Mode::kPenetrationPerRev);
  // Only the integral step Ki e = 500 * (0.5 - 0.7) of the R/N loop moves the demand.
  EXPECT_NEAR(at_switch, before + 500.0 * (0.5 - 0.7), 1e-3);
}

TEST(Controller, DerivativeIsLimited) {
  ControllerSettings s = Thesis();
  s.computation_delay_samples = 0;
  s.rn_loop.kv = 1e6;
  s.rn_loop.minor_limit_psi = 250.0;
  const Controller controller(s);
  ControllerState state = controller.Initial(1000.0, {0.5, 2000.0});
  controller.Update(state, {0.9, 2000.0});
  EXPECT_DOUBLE_EQ(state.rn.minor_psi, 250.0);
}

TEST(ControllerSettings, RejectsNegativeAndNonFiniteGains) {
  ControllerSettings s = Thesis();
  s.rn_loop.kp = -1.0;
  EXPECT_THROW(s.Validate(), Error);
  s = Thesis();
  s.rot_loop.ki = std::numeric_limits<double>::infinity();
  EXPECT_THROW(s.Validate(), Error);
  s = Thesis();
  s.feed_max_psi = 0.0;
  EXPECT_THROW(Controller{s}, Error);
}

}  // namespace
}  // namespace drillkit::sim

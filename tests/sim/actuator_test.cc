#include "sim/actuator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/model_file.h"
#include "tests/test_support.h"

namespace drillkit::sim {
namespace {

// Eq. 6.2: 22.09 e^(-0.2 s) / (s^2 + 6.11 s + 22.09), unit step from rest at t = 0.
double RotaryStep(double t_s) {
  const double wn = 4.7, zeta = 0.65, delay = 0.2;
  if (t_s <= delay) return 0.0;
  const double tau = t_s - delay;
  const double root = std::sqrt(1.0 - zeta * zeta);
  return 1.0 - std::exp(-zeta * wn * tau) / root * std::sin(wn * root * tau + std::acos(zeta));
}

const model::DrillModel& Model() {
  static const model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  return model;
}

Actuator Rotary(DelayMethod method, double step_s = 0.001) {
  const auto& r = Model().rotary_actuator;
  return Actuator(filters::SecondOrderLowPass(r.wn_rad_per_s, r.zeta, r.gain), r.delay_s, method,
                  step_s);
}

// With the exact delay the sampled response is the analytic one to rounding: the delay is
// a whole number of steps and the input is held over each step.
TEST(RotaryActuator, ExactDelayStepMatchesTheAnalyticResponse) {
  const Actuator rotary = Rotary(DelayMethod::kExact);
  Actuator::State state = rotary.SteadyState(0.0);
  double worst = 0.0;
  double peak = 0.0;
  double peak_time_s = 0.0;
  for (int k = 1; k <= 4000; ++k) {
    rotary.Advance(state, 1.0);
    const double t = k * 0.001;
    worst = std::max(worst, std::abs(rotary.Output(state) - RotaryStep(t)));
    if (rotary.Output(state) > peak) {
      peak = rotary.Output(state);
      peak_time_s = t;
    }
  }
  EXPECT_LT(worst, 1e-9);
  // Overshoot e^(-pi zeta / sqrt(1 - zeta^2)) = 6.81 %, peak at delay + pi / wd = 0.9983 s.
  const double zeta = 0.65;
  EXPECT_NEAR(peak - 1.0, std::exp(-std::acos(-1.0) * zeta / std::sqrt(1.0 - zeta * zeta)), 1e-6);
  EXPECT_NEAR(peak_time_s, 0.2 + std::acos(-1.0) / (4.7 * std::sqrt(1.0 - zeta * zeta)), 1e-3);
}

// The Pade option rings in the first 0.2 s (an all-pass, it starts by going the wrong way)
// and then follows the exact response: within 2 % of the unit step from 0.4 s on.
TEST(RotaryActuator, PadeDelayApproachesTheExactResponse) {
  const Actuator rotary = Rotary(DelayMethod::kPade4);
  Actuator::State state = rotary.SteadyState(0.0);
  double worst_after = 0.0;
  for (int k = 1; k <= 8000; ++k) {  // 8 s: the analytic transient is below 1e-10
    rotary.Advance(state, 1.0);
    const double t = k * 0.001;
    if (t >= 0.4)
      worst_after = std::max(worst_after, std::abs(rotary.Output(state) - RotaryStep(t)));
  }
  EXPECT_LT(worst_after, 0.02);
  EXPECT_NEAR(rotary.Output(state), 1.0, 1e-6);
}

TEST(FeedActuator, FirstOrderPlusDelayStep) {
  const auto& f = Model().feed_actuator;
  const Actuator feed(filters::FirstOrderLowPass(f.tau_s, f.gain), f.delay_s, DelayMethod::kExact,
                      0.001);
  Actuator::State state = feed.SteadyState(500.0);
  EXPECT_NEAR(feed.Output(state), 500.0, 1e-9);
  for (int k = 1; k <= 2000; ++k) {
    feed.Advance(state, 1000.0);
    const double t = k * 0.001;
    const double expected = t <= 0.2 ? 500.0 : 500.0 + 500.0 * (1.0 - std::exp(-(t - 0.2) / 0.3));
    ASSERT_NEAR(feed.Output(state), expected, 1e-8) << t;
  }
}

TEST(Actuator, SteadyStateAndOutputRate) {
  const Actuator rotary = Rotary(DelayMethod::kExact);
  const Actuator::State state = rotary.SteadyState(80.0);
  EXPECT_NEAR(rotary.Output(state), 80.0, 1e-9);
  EXPECT_NEAR(rotary.OutputRate(state), 0.0, 1e-9);
  // Inside the 0.2 s delay after a step the actuator has not seen it: no acceleration yet.
  Actuator::State stepped = state;
  for (int k = 0; k < 150; ++k) rotary.Advance(stepped, 100.0);
  EXPECT_NEAR(rotary.OutputRate(stepped), 0.0, 1e-9);
  for (int k = 0; k < 100; ++k) rotary.Advance(stepped, 100.0);
  EXPECT_GT(rotary.OutputRate(stepped), 1.0);
  const Actuator pade = Rotary(DelayMethod::kPade4);
  EXPECT_NEAR(pade.Output(pade.SteadyState(80.0)), 80.0, 1e-9);
}

}  // namespace
}  // namespace drillkit::sim

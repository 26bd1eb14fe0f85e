#include "filters/state_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.h"
#include "filters/delay.h"

namespace drillkit::filters {
namespace {

std::complex<double> Evaluate(const Eigen::VectorXd& coefficients, std::complex<double> s) {
  std::complex<double> value = 0.0;
  for (Eigen::Index i = 0; i < coefficients.size(); ++i) value = value * s + coefficients[i];
  return value;
}

// Exact ZOH of a first-order lag against the closed form: Phi = e^(-h/tau),
// Gamma = gain (1 - e^(-h/tau)).
TEST(DiscretizeZeroOrderHold, FirstOrderMatchesClosedForm) {
  const DiscreteStateSpace d = DiscretizeZeroOrderHold(FirstOrderLowPass(0.3, 2.0), 0.01);
  EXPECT_NEAR(d.Phi(0, 0), std::exp(-0.01 / 0.3), 1e-14);
  EXPECT_NEAR(d.Gamma[0], 2.0 * (1.0 - std::exp(-0.01 / 0.3)), 1e-14);
}

// A sampled step response of the second-order system equals the analytic one at every
// sample (the input really is constant over each step, so ZOH is exact).
TEST(DiscretizeZeroOrderHold, SecondOrderStepIsExactAtSamples) {
  const double wn = 4.7;
  const double zeta = 0.65;
  const double h = 0.001;
  const DiscreteStateSpace d = DiscretizeZeroOrderHold(SecondOrderLowPass(wn, zeta, 1.0), h);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  double worst = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    x = d.Phi * x + d.Gamma;
    const double t = k * h;
    const double analytic = 1.0 - std::exp(-zeta * wn * t) / std::sqrt(1.0 - zeta * zeta) *
                                      std::sin(wd * t + std::acos(zeta));
    worst = std::max(worst, std::abs(d.C.dot(x) - analytic));
  }
  EXPECT_LT(worst, 1e-11);
}

TEST(TransferFunctionToStateSpace, ReproducesTheFrequencyResponse) {
  Eigen::VectorXd num(3);
  num << 1.0, -2.0, 3.0;
  Eigen::VectorXd den(4);
  den << 2.0, 1.0, 4.0, 5.0;
  const ContinuousStateSpace ss = TransferFunctionToStateSpace(num, den);
  for (const double w : {0.1, 1.0, 7.0}) {
    const std::complex<double> s(0.0, w);
    const Eigen::MatrixXcd resolvent =
        (s * Eigen::MatrixXcd::Identity(3, 3) - ss.A.cast<std::complex<double>>()).inverse();
    const std::complex<double> h =
        (ss.C.cast<std::complex<double>>() * resolvent * ss.B.cast<std::complex<double>>())(0, 0) +
        ss.D;
    const std::complex<double> expected = Evaluate(num, s) / Evaluate(den, s);
    EXPECT_NEAR(std::abs(h - expected), 0.0, 1e-12) << w;
  }
}

// The 4th-order Pade approximant is all-pass, and its phase follows -w T closely below
// w T = 3 (its phase error grows as (w T)^9 / ...: under 1e-3 rad there).
TEST(PadeDelay, FourthOrderIsAllPassWithNearExactPhase) {
  const double delay_s = 0.2;
  const TransferFunction pade = PadeDelay(4, delay_s);
  for (double w = 0.5; w <= 15.0; w += 0.5) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> h = Evaluate(pade.num, s) / Evaluate(pade.den, s);
    EXPECT_NEAR(std::abs(h), 1.0, 1e-12) << w;
    const double exact = -w * delay_s;
    // Unwrap against the exact phase.
    double phase = std::arg(h);
    while (phase - exact > std::numbers::pi) phase -= 2.0 * std::numbers::pi;
    while (phase - exact < -std::numbers::pi) phase += 2.0 * std::numbers::pi;
    if (w * delay_s <= 3.0) {
      EXPECT_NEAR(phase, exact, 1e-3) << w;
    }
  }
  EXPECT_DOUBLE_EQ(PadeDelay(4, 0.0).num[0], 1.0);
}

TEST(DelayLine, WholeStepDelayIsExact) {
  const DelayLine line(0.2, 0.001);
  DelayLine::State state = line.MakeState(0.0);
  for (int k = 0; k < 400; ++k) {
    const double out = line.Process(state, static_cast<double>(k));
    EXPECT_DOUBLE_EQ(out, k >= 200 ? static_cast<double>(k - 200) : 0.0) << k;
  }
}

// A delay line longer than 1e7 samples is refused before its history is allocated (a delay
// of 1e6 s at 1 ms once asked for 8 GB); 1e7 exactly is the limit and allowed.
TEST(DelayLine, RefusesMoreSamplesThanItsCeiling) {
  try {
    const DelayLine line(1e6, 0.001);
    FAIL() << "expected the ceiling";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(),
                 "a delay of 1e+06 s at the step 0.001 s needs 1e+09 samples, above drillkit's "
                 "limit of 1e+07 per delay line");
  }
  EXPECT_NO_THROW(DelayLine(10.0, 1e-6));
}

// A fractional delay interpolates linearly, so a ramp comes out exactly delayed.
TEST(DelayLine, FractionalDelayIsExactOnARamp) {
  const double step_s = 0.01;
  const DelayLine line(0.0537, step_s);
  DelayLine::State state = line.MakeState(0.0);
  for (int k = 0; k < 50; ++k) {
    const double t = k * step_s;
    const double out = line.Process(state, t);
    if (t > 0.07) {
      EXPECT_NEAR(out, t - 0.0537, 1e-12) << k;
    }
  }
}

TEST(Series, CascadesTwoLags) {
  const ContinuousStateSpace both =
      Series(FirstOrderLowPass(0.5, 2.0), FirstOrderLowPass(0.1, 3.0));
  // DC gain 6: -C A^-1 B.
  EXPECT_NEAR((-both.C * both.A.inverse() * both.B)(0, 0), 6.0, 1e-12);
}

}  // namespace
}  // namespace drillkit::filters

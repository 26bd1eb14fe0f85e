// The exact zero-order-hold response of the actuator lags (eqs 6.2, 6.4) against their
// closed-form step responses (a held step is the one input for which both are exact, so
// they agree to rounding), and its sensitivities against central differences.
#include "identification/delayed_lag.h"

#include <gtest/gtest.h>

#include <cmath>

namespace drillkit::identification {
namespace {

constexpr double kRateHz = 200.0;
constexpr int kSamples = 1200;
constexpr int kStepAt = 100;  // the input is 0 before this sample, 1 from it

std::vector<double> HeldStep() {
  std::vector<double> v(kSamples, 0.0);
  for (int k = kStepAt; k < kSamples; ++k) v[static_cast<std::size_t>(k)] = 1.0;
  return v;
}

// The unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2) at t (0 before 0).
double SecondOrderStep(double t, double wn, double zeta) {
  if (t <= 0.0) return 0.0;
  if (zeta < 1.0) {
    const double wd = wn * std::sqrt(1.0 - zeta * zeta);
    return 1.0 - std::exp(-zeta * wn * t) *
                     (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
  }
  const double root = wn * std::sqrt(zeta * zeta - 1.0);
  const double p1 = -zeta * wn + root, p2 = -zeta * wn - root;
  return 1.0 + (p2 * std::exp(p1 * t) - p1 * std::exp(p2 * t)) / (p1 - p2);
}

void ExpectStep(Lag lag, const Eigen::VectorXd& q, const auto& closed_form) {
  Eigen::VectorXd y(kSamples);
  DelayedLag(lag, q, kRateHz).Respond(HeldStep(), y);
  const double delay_s = q(q.size() - 1);
  double worst = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double t = (k - kStepAt) / kRateHz - delay_s;
    worst = std::max(worst, std::abs(y(k) - closed_form(t)));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(DelayedLag, SecondOrderStepIsTheClosedForm) {
  // The delay off the sample grid (0.2037 s = 40.74 samples) and on it (0.2 s).
  for (const double delay_s : {0.2037, 0.2, 0.0}) {
    for (const double zeta : {0.65, 1.5}) {
      ExpectStep(Lag::kSecondOrder, Eigen::Vector3d(4.7, zeta, delay_s),
                 [&](double t) { return SecondOrderStep(t, 4.7, zeta); });
    }
  }
}

TEST(DelayedLag, FirstOrderStepIsTheClosedForm) {
  for (const double delay_s : {0.1913, 0.2}) {
    ExpectStep(Lag::kFirstOrder, Eigen::Vector2d(0.3, delay_s),
               [](double t) { return t <= 0.0 ? 0.0 : 1.0 - std::exp(-t / 0.3); });
  }
}

// A smooth input of no special form: a filtered step with a ripple.
std::vector<double> Wavy() {
  std::vector<double> v(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const double t = k / kRateHz;
    v[static_cast<std::size_t>(k)] =
        (t > 0.5 ? 1.0 - std::exp(-(t - 0.5) / 0.05) : 0.0) + 0.1 * std::sin(7.0 * t);
  }
  return v;
}

void ExpectSensitivities(Lag lag, const Eigen::VectorXd& q) {
  const auto p = q.size();
  Eigen::VectorXd y(kSamples);
  Eigen::MatrixXd sensitivity(kSamples, p);
  const std::vector<double> v = Wavy();
  DelayedLag(lag, q, kRateHz).Respond(v, y, sensitivity);
  for (Eigen::Index j = 0; j < p; ++j) {
    // Central differences: truncation ~ step^2 |y'''|, rounding ~ 1e-16 / step; a step of
    // 1e-6 of the parameter leaves both near 1e-8 of the sensitivity's scale.
    const double step = 1e-6 * std::max(1.0, std::abs(q(j)));
    Eigen::VectorXd up = q, down = q, y_up(kSamples), y_down(kSamples);
    up(j) += step, down(j) -= step;
    DelayedLag(lag, up, kRateHz).Respond(v, y_up);
    DelayedLag(lag, down, kRateHz).Respond(v, y_down);
    const Eigen::VectorXd numeric = (y_up - y_down) / (2.0 * step);
    const double scale = numeric.cwiseAbs().maxCoeff();
    EXPECT_LT((sensitivity.col(j) - numeric).cwiseAbs().maxCoeff(), 1e-6 * scale)
        << "parameter " << j;
  }
}

TEST(DelayedLag, SensitivitiesAreTheDerivatives) {
  // Delays mid-sample: the response is smooth in the delay there.
  ExpectSensitivities(Lag::kSecondOrder, Eigen::Vector3d(4.7, 0.65, 0.2025));
  ExpectSensitivities(Lag::kSecondOrder, Eigen::Vector3d(12.0, 1.3, 0.0125));
  ExpectSensitivities(Lag::kFirstOrder, Eigen::Vector2d(0.3, 0.1975));
}

}  // namespace
}  // namespace drillkit::identification

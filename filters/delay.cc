#include "filters/delay.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/limits.h"

namespace drillkit::filters {

TransferFunction PadeDelay(int order, double delay_s) {
  if (order < 1 || order > 10) throw Error("the Pade order must be in [1, 10]");
  if (!(delay_s >= 0.0)) throw Error("the delay must be >= 0");
  // e^(-sT) ~ sum_k c_k (-sT)^k / sum_k c_k (sT)^k with
  // c_k = (2n - k)! n! / ((2n)! k! (n - k)!).
  TransferFunction tf;
  tf.num = Eigen::VectorXd::Zero(order + 1);
  tf.den = Eigen::VectorXd::Zero(order + 1);
  double c = 1.0;  // c_0
  for (int k = 0; k <= order; ++k) {
    if (k > 0)
      c *= static_cast<double>(order - k + 1) / (k * static_cast<double>(2 * order - k + 1));
    const double power = c * std::pow(delay_s, k);
    tf.den[order - k] = power;
    tf.num[order - k] = (k % 2 == 0 ? 1.0 : -1.0) * power;
  }
  if (delay_s == 0.0) {
    tf.num = Eigen::VectorXd::Ones(1);
    tf.den = Eigen::VectorXd::Ones(1);
  }
  return tf;
}

DelayLine::DelayLine(double delay_s, double step_s) {
  if (!(delay_s >= 0.0) || !std::isfinite(delay_s)) throw Error("the delay must be >= 0");
  if (!(step_s > 0.0)) throw Error("the delay line step must be positive");
  const double steps = delay_s / step_s;
  if (!(steps <= kMaxDelayLineSamples)) {
    std::ostringstream text;
    text << "a delay of " << delay_s << " s at the step " << step_s << " s needs " << steps
         << " samples, above drillkit's limit of " << kMaxDelayLineSamples << " per delay line";
    throw Error(text.str());
  }
  // A delay within 1e-9 of a whole number of steps is taken as whole, so 0.2 s at 1 ms is
  // exactly 200 samples despite rounding in 0.2 / 0.001.
  const double nearest = std::round(steps);
  const double whole = std::abs(steps - nearest) < 1e-9 ? nearest : std::floor(steps);
  whole_steps_ = static_cast<std::size_t>(whole);
  fraction_ = std::abs(steps - nearest) < 1e-9 ? 0.0 : steps - whole;
}

DelayLine::State DelayLine::MakeState(double initial) const {
  State state;
  state.history.assign(whole_steps_ + 2, initial);
  state.newest = 0;
  return state;
}

}  // namespace drillkit::filters

#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "filters/state_space.h"

namespace drillkit::filters {

// The coefficients of the order-n Pade approximation of e^(-delay s), as a transfer function
// num(s)/den(s) in descending powers of s: num has the alternating-sign coefficients of den.
// n in [1, 10]; delay_s >= 0 (0 gives H = 1).
struct TransferFunction {
  Eigen::VectorXd num;
  Eigen::VectorXd den;
};
TransferFunction PadeDelay(int order, double delay_s);

// An exact delay of `delay_s` for a signal sampled every `step_s`, with the fractional part
// of delay_s / step_s interpolated linearly between samples. The history lives in a state
// object, so one DelayLine serves any number of runs.
class DelayLine {
 public:
  struct State {
    std::vector<double> history;  // ring buffer of past inputs
    std::size_t newest = 0;       // index of the most recent input
  };

  // delay_s >= 0, step_s > 0; throws drillkit::Error otherwise.
  DelayLine(double delay_s, double step_s);

  // A state whose whole history holds `initial` (the signal was constant before t = 0).
  State MakeState(double initial) const;
  // Pushes x[k] and returns x(t_k - delay).
  double Process(State& state, double input) const {
    state.newest = state.newest + 1 == state.history.size() ? 0 : state.newest + 1;
    state.history[state.newest] = input;
    const double later = At(state, whole_steps_);
    if (fraction_ == 0.0) return later;
    return later + fraction_ * (At(state, whole_steps_ + 1) - later);
  }

 private:
  // steps_back < history size, so one conditional wrap replaces a modulo.
  double At(const State& state, std::size_t steps_back) const {
    const std::size_t size = state.history.size();
    const std::size_t index =
        state.newest >= steps_back ? state.newest - steps_back : state.newest + size - steps_back;
    return state.history[index];
  }

  std::size_t whole_steps_;
  double fraction_;
};

}  // namespace drillkit::filters

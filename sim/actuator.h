#pragma once

#include <Eigen/Dense>
#include <array>

#include "filters/delay.h"
#include "filters/state_space.h"

namespace drillkit::sim {

// How an actuator's transport delay e^(-delay s) is simulated.
enum class DelayMethod {
  kExact,  // a delay line at the integration step, fractional delays interpolated linearly
  kPade4,  // the thesis's 4th-order Pade approximation (section 6.2), in series
};

// A linear actuator with transport delay, sampled exactly (zero-order hold) at a fixed step:
// the input, held over each step, passes the delay and then the lag dynamics. Immutable; its
// state is an ActuatorState. At most 6 states, so the state never touches the heap.
class Actuator {
 public:
  static constexpr int kMaxStates = 6;

  struct State {
    std::array<double, kMaxStates> x{};
    filters::DelayLine::State delay;
    double applied_input = 0.0;  // the input after the delay line, held over the last step
  };

  // `lag` is the delay-free dynamics (D = 0, unit DC gain times its own gain).
  Actuator(const filters::ContinuousStateSpace& lag,
           double delay_s,
           DelayMethod method,
           double step_s);

  // The state at rest with input and output steady at `input` times the DC gain.
  State SteadyState(double input) const;
  // Advances one step with `input` held over it: x <- Phi x + Gamma u. Written out over
  // plain arrays: a fixed-capacity Eigen product costs several times more at 1-6 states.
  void Advance(State& state, double input) const {
    const double u = method_ == DelayMethod::kExact ? delay_.Process(state.delay, input) : input;
    state.applied_input = u;
    // The sizes of the thesis's actuators get unrolled products.
    switch (states_) {
      case 1:
        Step<1>(state.x, u);
        break;
      case 2:
        Step<2>(state.x, u);
        break;
      case 5:
        Step<5>(state.x, u);
        break;
      default:
        Step<kMaxStates>(state.x, u);
        break;
    }
  }
  double Output(const State& state) const { return Dot(c_, state.x); }
  // d(output)/dt with the last applied input held: C (A x + B u).
  double OutputRate(const State& state) const {
    return Dot(ca_, state.x) + cb_ * state.applied_input;
  }
  int states() const { return states_; }

 private:
  // x <- Phi x + Gamma u over the first N states (the rest of Phi and Gamma are zero).
  template <int N>
  void Step(std::array<double, kMaxStates>& x, double u) const {
    std::array<double, N> next;
    for (int i = 0; i < N; ++i) {
      double sum = gamma_[i] * u;
      for (int j = 0; j < N; ++j) sum += phi_[i * kMaxStates + j] * x[j];
      next[i] = sum;
    }
    for (int i = 0; i < N; ++i) x[i] = next[i];
  }

  double Dot(const std::array<double, kMaxStates>& row,
             const std::array<double, kMaxStates>& x) const {
    double sum = 0.0;
    for (int i = 0; i < states_; ++i) sum += row[i] * x[i];
    return sum;
  }

  DelayMethod method_;
  filters::DelayLine delay_;
  int states_ = 0;
  std::array<double, kMaxStates * kMaxStates> phi_{};  // row-major
  std::array<double, kMaxStates> gamma_{};
  std::array<double, kMaxStates> c_{};
  std::array<double, kMaxStates> ca_{};
  double cb_ = 0.0;
  Eigen::MatrixXd a_;
  Eigen::VectorXd b_;
};

}  // namespace drillkit::sim

#pragma once

#include <Eigen/Dense>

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
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxStates>;
  using Row = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxStates>;

  struct State {
    Vector x;
    filters::DelayLine::State delay;
  };

  // `lag` is the delay-free dynamics (D = 0, unit DC gain times its own gain).
  Actuator(const filters::ContinuousStateSpace& lag,
           double delay_s,
           DelayMethod method,
           double step_s);

  // The state at rest with input and output steady at `input` times the DC gain.
  State SteadyState(double input) const;
  // Advances one step with `input` held over it.
  void Advance(State& state, double input) const {
    const double delayed =
        method_ == DelayMethod::kExact ? delay_.Process(state.delay, input) : input;
    state.x = phi_ * state.x + gamma_ * delayed;
  }
  double Output(const State& state) const { return c_.dot(state.x); }
  // d(output)/dt at the start of the next step with `input` held: C (A x + B u).
  double OutputRate(const State& state, double input) const {
    return ca_.dot(state.x) + cb_ * input;
  }

 private:
  DelayMethod method_;
  filters::DelayLine delay_;
  Matrix phi_;
  Vector gamma_;
  Row c_;
  Row ca_;
  double cb_;
  Matrix a_;
  Vector b_;
};

}  // namespace drillkit::sim

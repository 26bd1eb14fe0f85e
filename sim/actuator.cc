#include "sim/actuator.h"

#include <stdexcept>

#include "core/error.h"

namespace drillkit::sim {
namespace {

filters::ContinuousStateSpace WithDelay(const filters::ContinuousStateSpace& lag,
                                        double delay_s,
                                        DelayMethod method) {
  if (method == DelayMethod::kExact || delay_s == 0.0) return lag;
  const filters::TransferFunction pade = filters::PadeDelay(4, delay_s);
  return filters::Series(filters::TransferFunctionToStateSpace(pade.num, pade.den), lag);
}

}  // namespace

Actuator::Actuator(const filters::ContinuousStateSpace& lag,
                   double delay_s,
                   DelayMethod method,
                   double step_s)
    : method_(method), delay_(method == DelayMethod::kExact ? delay_s : 0.0, step_s) {
  const filters::ContinuousStateSpace system = WithDelay(lag, delay_s, method);
  if (system.A.rows() > kMaxStates) throw std::logic_error("an actuator has more than 6 states");
  if (system.D != 0.0) throw std::logic_error("an actuator must have no direct feed-through");
  const filters::DiscreteStateSpace discrete = filters::DiscretizeZeroOrderHold(system, step_s);
  states_ = static_cast<int>(system.A.rows());
  const Eigen::RowVectorXd ca = system.C * system.A;
  for (int i = 0; i < states_; ++i) {
    for (int j = 0; j < states_; ++j) phi_[i * kMaxStates + j] = discrete.Phi(i, j);
    gamma_[i] = discrete.Gamma[i];
    c_[i] = discrete.C[i];
    ca_[i] = ca[i];
  }
  cb_ = system.C.dot(system.B);
  a_ = system.A;
  b_ = system.B;
}

Actuator::State Actuator::SteadyState(double input) const {
  State state;
  // At rest A x + B u = 0.
  const Eigen::VectorXd x = a_.fullPivLu().solve(-b_ * input);
  for (int i = 0; i < states_; ++i) state.x[i] = x[i];
  state.delay = delay_.MakeState(input);
  state.applied_input = input;
  return state;
}

}  // namespace drillkit::sim

#include "sim/actuator.h"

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
  if (system.A.rows() > kMaxStates) throw Error("an actuator has more than 6 states");
  if (system.D != 0.0) throw Error("an actuator must have no direct feed-through");
  const filters::DiscreteStateSpace discrete = filters::DiscretizeZeroOrderHold(system, step_s);
  phi_ = discrete.Phi;
  gamma_ = discrete.Gamma;
  c_ = discrete.C;
  a_ = system.A;
  b_ = system.B;
  ca_ = system.C * system.A;
  cb_ = system.C.dot(system.B);
}

Actuator::State Actuator::SteadyState(double input) const {
  State state;
  // At rest A x + B u = 0.
  const Eigen::MatrixXd a = a_;
  const Eigen::VectorXd b = b_;
  state.x = a.fullPivLu().solve(-b * input);
  state.delay = delay_.MakeState(input);
  return state;
}

}  // namespace drillkit::sim

#pragma once

#include <Eigen/Dense>

namespace drillkit::filters {

// A continuous-time single-input single-output linear system
//   dx/dt = A x + B u,   y = C x + D u.
struct ContinuousStateSpace {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;
};

// The same system sampled every `step_s` with the input held constant over each step:
//   x[k+1] = Phi x[k] + Gamma u[k],   y[k] = C x[k] + D u[k],
// Phi = e^(A h), Gamma = integral_0^h e^(A t) dt B (exact zero-order-hold discretisation,
// computed as one matrix exponential of [[A, B], [0, 0]] h).
struct DiscreteStateSpace {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma;
  Eigen::RowVectorXd C;
  double D = 0.0;
  double step_s = 0.0;
};

// Throws drillkit::Error when the matrices' sizes disagree or step_s is not positive.
DiscreteStateSpace DiscretizeZeroOrderHold(const ContinuousStateSpace& system, double step_s);

// Controllable canonical realisation of H(s) = num(s) / den(s); coefficients are in
// descending powers of s, den[0] != 0 and deg num <= deg den.
ContinuousStateSpace TransferFunctionToStateSpace(const Eigen::VectorXd& num,
                                                  const Eigen::VectorXd& den);

// Second-order-plus-gain G(s) = gain wn^2 / (s^2 + 2 zeta wn s + wn^2) (eq. 6.2 without its
// delay), states [y, dy/dt].
ContinuousStateSpace SecondOrderLowPass(double wn_rad_per_s, double zeta, double gain);

// First-order G(s) = gain / (tau s + 1) (eq. 6.4 without its delay), state [y].
ContinuousStateSpace FirstOrderLowPass(double tau_s, double gain);

}  // namespace drillkit::filters

namespace drillkit::filters {

// `first` feeding `second` (u -> first -> second -> y), states [x_first; x_second].
ContinuousStateSpace Series(const ContinuousStateSpace& first, const ContinuousStateSpace& second);

}  // namespace drillkit::filters

#pragma once

#include <Eigen/Dense>
#include <vector>

namespace drillkit::identification {

// The unit-gain lags of the actuator models, each with a delay d:
//   second order (eq 6.2): wn^2 e^(-d s) / (s^2 + 2 zeta wn s + wn^2), q = (wn_rad_per_s, zeta,
//   d_s); first order (eq 6.4): e^(-d s) / (tau s + 1), q = (tau_s, d_s).
enum class Lag { kSecondOrder, kFirstOrder };

// The number of parameters q of `lag`.
int LagParameters(Lag lag);

// The lag's response from rest at the samples k = 0..n-1 (step 1 / rate_hz) to the input v
// held constant from each sample to the next (a zero-order hold; v before its first sample
// is v[0]), exact for that input: with the delay d = m h + f (0 <= f < h), the state of
// x' = A x + B u steps as
//   x[k+1] = Phi x[k] + Gamma0 v[k-m] + Gamma1 v[k-m-1],
//   Phi = e^(A h), Gamma0 = Psi(h - f), Gamma1 = Psi(h) - Psi(h - f), Psi(t) = int_0^t e^(A s) ds
//   B,
// the matrices from the exponential of [A B; 0 0] (the modified z-transform of the delay).
// The sensitivities dy/dq, when asked, step alongside: those of Phi and Psi from the block
// exponential of Van Loan (1978), and dGamma0/df = -e^(A (h - f)) B exactly.
class DelayedLag {
 public:
  DelayedLag(Lag lag, const Eigen::VectorXd& q, double rate_hz);

  // y (sized n) for the input v (n samples).
  void Respond(const std::vector<double>& v, Eigen::Ref<Eigen::VectorXd> y) const;
  // The same with dy/dq in the columns of `sensitivity` (n x LagParameters(lag)).
  void Respond(const std::vector<double>& v,
               Eigen::Ref<Eigen::VectorXd> y,
               Eigen::Ref<Eigen::MatrixXd> sensitivity) const;

 private:
  template <int N, int K>
  void Run(const std::vector<double>& v,
           Eigen::Ref<Eigen::VectorXd> y,
           Eigen::Ref<Eigen::MatrixXd>* sensitivity) const;

  Lag lag_;
  Eigen::VectorXd q_;
  double step_s_;
};

}  // namespace drillkit::identification

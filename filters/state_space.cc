#include "filters/state_space.h"

#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/error.h"

namespace drillkit::filters {

DiscreteStateSpace DiscretizeZeroOrderHold(const ContinuousStateSpace& system, double step_s) {
  const Eigen::Index n = system.A.rows();
  if (system.A.cols() != n || system.B.size() != n || system.C.size() != n) {
    throw std::logic_error("state-space matrices have inconsistent sizes");
  }
  if (!(step_s > 0.0)) throw Error("the discretisation step must be positive");
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
  augmented.topLeftCorner(n, n) = system.A * step_s;
  augmented.topRightCorner(n, 1) = system.B * step_s;
  const Eigen::MatrixXd exponential = augmented.exp();
  DiscreteStateSpace discrete;
  discrete.Phi = exponential.topLeftCorner(n, n);
  discrete.Gamma = exponential.topRightCorner(n, 1);
  discrete.C = system.C;
  discrete.D = system.D;
  discrete.step_s = step_s;
  return discrete;
}

ContinuousStateSpace TransferFunctionToStateSpace(const Eigen::VectorXd& num,
                                                  const Eigen::VectorXd& den) {
  if (den.size() < 1 || den[0] == 0.0) throw Error("the denominator's leading coefficient is 0");
  if (num.size() > den.size()) throw Error("the transfer function is not proper");
  const Eigen::Index n = den.size() - 1;
  const Eigen::VectorXd a = den / den[0];
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);
  b.tail(num.size()) = num / den[0];
  ContinuousStateSpace system;
  system.A = Eigen::MatrixXd::Zero(n, n);
  system.B = Eigen::VectorXd::Zero(n);
  system.C = Eigen::RowVectorXd::Zero(n);
  system.D = b[0];
  if (n == 0) return system;
  // x1' = x2, ..., xn' = -a_n x1 - ... - a_1 xn + u; y = sum (b_i - b_0 a_i) x_{n-i+1} + b0 u.
  for (Eigen::Index i = 0; i + 1 < n; ++i) system.A(i, i + 1) = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    system.A(n - 1, i) = -a[n - i];
    system.C[i] = b[n - i] - b[0] * a[n - i];
  }
  system.B[n - 1] = 1.0;
  return system;
}

ContinuousStateSpace SecondOrderLowPass(double wn_rad_per_s, double zeta, double gain) {
  ContinuousStateSpace system;
  system.A = Eigen::MatrixXd(2, 2);
  system.A << 0.0, 1.0, -wn_rad_per_s * wn_rad_per_s, -2.0 * zeta * wn_rad_per_s;
  system.B = Eigen::VectorXd(2);
  system.B << 0.0, gain * wn_rad_per_s * wn_rad_per_s;
  system.C = Eigen::RowVectorXd(2);
  system.C << 1.0, 0.0;
  return system;
}

ContinuousStateSpace FirstOrderLowPass(double tau_s, double gain) {
  ContinuousStateSpace system;
  system.A = Eigen::MatrixXd::Constant(1, 1, -1.0 / tau_s);
  system.B = Eigen::VectorXd::Constant(1, gain / tau_s);
  system.C = Eigen::RowVectorXd::Constant(1, 1.0);
  return system;
}

}  // namespace drillkit::filters

namespace drillkit::filters {

ContinuousStateSpace Series(const ContinuousStateSpace& first, const ContinuousStateSpace& second) {
  const Eigen::Index n1 = first.A.rows();
  const Eigen::Index n2 = second.A.rows();
  ContinuousStateSpace system;
  system.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  system.A.topLeftCorner(n1, n1) = first.A;
  system.A.bottomLeftCorner(n2, n1) = second.B * first.C;
  system.A.bottomRightCorner(n2, n2) = second.A;
  system.B = Eigen::VectorXd::Zero(n1 + n2);
  system.B.head(n1) = first.B;
  system.B.tail(n2) = second.B * first.D;
  system.C = Eigen::RowVectorXd::Zero(n1 + n2);
  system.C.head(n1) = second.D * first.C;
  system.C.tail(n2) = second.C;
  system.D = second.D * first.D;
  return system;
}

}  // namespace drillkit::filters

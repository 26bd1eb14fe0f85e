#include "regression/least_squares.h"

#include <cmath>
#include <limits>

namespace drillkit::regression {

LinearFit FitLinear(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  LinearFit fit;
  const auto n = x.rows();
  const auto p = x.cols();
  fit.observations = static_cast<int>(n);
  fit.dof = static_cast<int>(n - p);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  fit.full_rank = qr.rank() == p;
  fit.coefficients = qr.solve(y);
  const Eigen::VectorXd residual = y - x * fit.coefficients;
  fit.residual_sum_of_squares = residual.squaredNorm();
  const double total = (y.array() - y.mean()).square().sum();
  fit.r2 = total > 0.0 ? 1.0 - fit.residual_sum_of_squares / total : 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!fit.full_rank || fit.dof < 1) {
    fit.covariance = Eigen::MatrixXd::Constant(p, p, nan);
    fit.standard_errors = Eigen::VectorXd::Constant(p, nan);
    return fit;
  }
  // (X^T X)^-1 = P R^-1 R^-T P^T from X P = Q R.
  const Eigen::MatrixXd r =
      qr.matrixR().topLeftCorner(p, p).template triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inverse =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd unpivoted = r_inverse * r_inverse.transpose();
  const auto& permutation = qr.colsPermutation();
  const Eigen::MatrixXd inverse = permutation * unpivoted * permutation.transpose();
  const double variance = fit.residual_sum_of_squares / fit.dof;
  fit.covariance = variance * inverse;
  fit.standard_errors = fit.covariance.diagonal().cwiseSqrt();
  return fit;
}

}  // namespace drillkit::regression

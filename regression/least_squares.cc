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

double StudentT95(int dof) {
  // Exact quantiles to dof 30; beyond, the Cornish-Fisher expansion about the normal's
  // 1.959964 (error below 1e-4 for dof > 30).
  static constexpr double kTable[] = {
      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
      2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
      2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof < 1) return std::numeric_limits<double>::quiet_NaN();
  if (dof <= 30) return kTable[dof - 1];
  const double z = 1.959964;
  const double v = dof;
  return z + (z * z * z + z) / (4 * v) +
         (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * v * v);
}

}  // namespace drillkit::regression

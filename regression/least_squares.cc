#include "regression/least_squares.h"

#include <cmath>
#include <limits>

#include "fitting/levenberg_marquardt.h"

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
    fit.covariance = fit.inverse_gram = Eigen::MatrixXd::Constant(p, p, nan);
    fit.standard_errors = Eigen::VectorXd::Constant(p, nan);
    return fit;
  }
  fit.inverse_gram = fitting::InverseGram(qr);
  const double variance = fit.residual_sum_of_squares / fit.dof;
  fit.covariance = variance * fit.inverse_gram;
  fit.standard_errors = fit.covariance.diagonal().cwiseSqrt();
  return fit;
}

}  // namespace drillkit::regression

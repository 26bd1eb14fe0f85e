#include "fitting/levenberg_marquardt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace drillkit::fitting {
namespace {

Eigen::VectorXd Clipped(Eigen::VectorXd q,
                        const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper) {
  return q.cwiseMax(lower).cwiseMin(upper);
}

}  // namespace

Eigen::MatrixXd InverseGram(const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr) {
  const auto p = qr.cols();
  const Eigen::MatrixXd r =
      qr.matrixR().topLeftCorner(p, p).template triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inverse =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd unpivoted = r_inverse * r_inverse.transpose();
  const auto& permutation = qr.colsPermutation();
  return permutation * unpivoted * permutation.transpose();
}

Eigen::MatrixXd InverseOfGram(const Eigen::MatrixXd& gram, bool& full_rank) {
  const auto p = gram.cols();
  const Eigen::VectorXd norms = gram.diagonal().cwiseSqrt();
  full_rank = (norms.array() > 0.0).all() && gram.allFinite();
  if (full_rank) {
    const Eigen::MatrixXd scaled =
        norms.cwiseInverse().asDiagonal() * gram * norms.cwiseInverse().asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
    const Eigen::VectorXd& values = eigen.eigenvalues();  // ascending
    full_rank = eigen.info() == Eigen::Success && values(0) > 1e-14 * values(p - 1);
    if (full_rank) {
      const Eigen::MatrixXd inverse = eigen.eigenvectors() * values.cwiseInverse().asDiagonal() *
                                      eigen.eigenvectors().transpose();
      return norms.cwiseInverse().asDiagonal() * inverse * norms.cwiseInverse().asDiagonal();
    }
  }
  return Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::quiet_NaN());
}

LeastSquaresSolution MinimizeSumOfSquares(const NormalEquations& normal,
                                          const Eigen::VectorXd& start,
                                          const Eigen::VectorXd& lower,
                                          const Eigen::VectorXd& upper,
                                          const LeastSquaresOptions& options) {
  LeastSquaresSolution out;
  Eigen::VectorXd q = Clipped(start, lower, upper);
  Eigen::MatrixXd gram, trial_gram;
  Eigen::VectorXd gradient, trial_gradient;
  double cost = normal(q, &gram, &gradient);
  double lambda = 1e-3, grow = 2.0;
  for (int iteration = 0; iteration < options.max_iterations && std::isfinite(cost); ++iteration) {
    if (gradient.cwiseAbs().maxCoeff() <= options.gradient_tolerance * std::max(cost, 1e-300))
      break;
    const Eigen::VectorXd scale = gram.diagonal().cwiseMax(1e-300);
    Eigen::MatrixXd damped = gram;
    damped.diagonal() += lambda * scale;
    // A parameter at a bound that the descent would push past stays there: the step is
    // solved for the others alone.
    Eigen::VectorXd rhs = -gradient;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if ((q(i) <= lower(i) && gradient(i) > 0.0) || (q(i) >= upper(i) && gradient(i) < 0.0)) {
        damped.row(i).setZero();
        damped.col(i).setZero();
        damped(i, i) = 1.0;
        rhs(i) = 0.0;
      }
    }
    const Eigen::VectorXd step = Clipped(q + damped.ldlt().solve(rhs), lower, upper) - q;
    const bool small_step =
        step.norm() <= options.parameter_tolerance * (q.norm() + options.parameter_tolerance);
    // The trial's normal equations with its cost: most steps are kept, and a kept step
    // needs them.
    const Eigen::VectorXd trial = q + step;
    const double trial_cost = normal(trial, &trial_gram, &trial_gradient);
    if (std::isfinite(trial_cost) && trial_cost < cost) {
      // The fall the linear model predicts: -2 g.dq - dq^T J^T J dq.
      const double predicted = -(2.0 * gradient.dot(step) + step.dot(gram * step));
      const double gain = predicted > 0.0 ? (cost - trial_cost) / predicted : 1.0;
      const bool small_fall = cost - trial_cost <= options.function_tolerance * cost;
      q = trial;
      cost = trial_cost;
      std::swap(gram, trial_gram);
      std::swap(gradient, trial_gradient);
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3));
      grow = 2.0;
      if (small_fall || small_step) break;
    } else {
      if (small_step) break;
      lambda *= grow;
      grow *= 2.0;
    }
  }
  out.q = q;
  out.rss = cost;
  out.usable = std::isfinite(out.rss) && q.allFinite();
  out.unscaled_covariance = InverseOfGram(gram, out.full_rank);
  return out;
}

Eigen::VectorXd StandardErrors(const LeastSquaresSolution& solution, Eigen::Index observations) {
  const auto p = solution.q.size();
  if (!solution.full_rank)
    return Eigen::VectorXd::Constant(p, std::numeric_limits<double>::quiet_NaN());
  const double variance =
      solution.rss / static_cast<double>(std::max<Eigen::Index>(1, observations - p));
  // A diagonal element of the inverse of a positive definite matrix is positive; rounding
  // may leave a tiny negative one, read as 0.
  return (variance * solution.unscaled_covariance.diagonal().array()).cwiseMax(0.0).sqrt().matrix();
}

LeastSquaresSolution SolveLeastSquares(const Residuals& residuals,
                                       const Eigen::VectorXd& start,
                                       const Eigen::VectorXd& lower,
                                       const Eigen::VectorXd& upper,
                                       const LeastSquaresOptions& options) {
  Eigen::VectorXd r;
  Eigen::MatrixXd jacobian;
  LeastSquaresSolution out = MinimizeSumOfSquares(
      [&](const Eigen::VectorXd& q, Eigen::MatrixXd* gram, Eigen::VectorXd* gradient) {
        residuals(q, r, gram != nullptr ? &jacobian : nullptr);
        if (gram != nullptr) {
          *gram = jacobian.transpose() * jacobian;
          *gradient = jacobian.transpose() * r;
        }
        return r.squaredNorm();
      },
      start, lower, upper, options);
  residuals(out.q, out.residuals, nullptr);
  return out;
}

}  // namespace drillkit::fitting

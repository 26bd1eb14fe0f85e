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

constexpr double kRoundingShare = 4.0 * std::numeric_limits<double>::epsilon();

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
  NormalEquationsAt at, trial_at;
  double cost = normal(q, &at);
  double lambda = options.initial_lambda, grow = 2.0;
  // Fletcher and Xu's switch: Gauss-Newton while its steps take a fifth of the cost or more;
  // the Hessian (when given and positive definite) once they take less, as they do where the
  // residuals that remain are not small and Gauss-Newton converges only linearly. A step the
  // Hessian proposed and the cost refused returns to Gauss-Newton.
  bool slow = false;
  for (int iteration = 0; iteration < options.max_iterations && std::isfinite(cost); ++iteration) {
    const Eigen::VectorXd& gradient = at.gradient;
    if (gradient.cwiseAbs().maxCoeff() <= options.gradient_tolerance * std::max(cost, 1e-300))
      break;
    const bool newton = slow && at.hessian.size() > 0 && at.hessian.allFinite() &&
                        Eigen::LLT<Eigen::MatrixXd>(at.hessian).info() == Eigen::Success;
    const Eigen::MatrixXd& curvature = newton ? at.hessian : at.gram;
    Eigen::VectorXd scale = at.gram.diagonal().cwiseMax(1e-300);
    // A parameter at a bound that the descent would push past stays there: the step is
    // solved for the others alone.
    Eigen::MatrixXd system = curvature;
    Eigen::VectorXd rhs = -gradient;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if ((q(i) <= lower(i) && gradient(i) > 0.0) || (q(i) >= upper(i) && gradient(i) < 0.0)) {
        system.row(i).setZero();
        system.col(i).setZero();
        system(i, i) = 1.0;
        rhs(i) = 0.0;
        scale(i) = 0.0;
      }
    }
    // Converged when even the undamped step would take no more of the cost than its rounding
    // (its predicted fall g^T C^-1 g within 4 eps of it): a trial there only measures
    // rounding.
    const Eigen::LDLT<Eigen::MatrixXd> undamped(system);
    const double decrement = undamped.info() == Eigen::Success && undamped.isPositive()
                                 ? rhs.dot(undamped.solve(rhs))
                                 : INFINITY;
    if (decrement >= 0.0 && decrement <= kRoundingShare * cost) break;
    Eigen::MatrixXd damped = system;
    damped.diagonal() += lambda * scale;
    const Eigen::VectorXd step = Clipped(q + damped.ldlt().solve(rhs), lower, upper) - q;
    // Small beside each parameter's own size: a parameter that runs off along a direction
    // the cost barely sees (Warren's a / W^2 N^b term vanishing) must not make every other
    // parameter's step look small beside |q| and stop the fit short of its optimum.
    const bool small_step =
        ((step.array().abs() -
          options.parameter_tolerance * (q.array().abs() + options.parameter_tolerance)) <= 0.0)
            .all();
    // The trial's normal equations with its cost: most steps are kept, and a kept step
    // needs them.
    const Eigen::VectorXd trial = q + step;
    const double trial_cost = normal(trial, &trial_at);
    if (std::isfinite(trial_cost) && trial_cost < cost) {
      // The fall the quadratic model predicts: -2 g.dq - dq^T curvature dq.
      const double predicted = -(2.0 * gradient.dot(step) + step.dot(curvature * step));
      const double gain = predicted > 0.0 ? (cost - trial_cost) / predicted : 1.0;
      const bool small_fall = cost - trial_cost <= options.function_tolerance * cost;
      slow = cost - trial_cost < 0.2 * cost;
      q = trial;
      cost = trial_cost;
      std::swap(at, trial_at);
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3));
      grow = 2.0;
      if (small_fall || small_step) break;
    } else {
      if (small_step) break;
      slow = false;
      lambda *= grow;
      grow *= 2.0;
    }
  }
  out.q = q;
  out.rss = cost;
  out.usable = std::isfinite(out.rss) && q.allFinite();
  out.unscaled_covariance = InverseOfGram(at.gram, out.full_rank);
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
      [&](const Eigen::VectorXd& q, NormalEquationsAt* at) {
        residuals(q, r, at != nullptr ? &jacobian : nullptr);
        if (at != nullptr) {
          at->gram = jacobian.transpose() * jacobian;
          at->gradient = jacobian.transpose() * r;
        }
        return r.squaredNorm();
      },
      start, lower, upper, options);
  residuals(out.q, out.residuals, nullptr);
  return out;
}

}  // namespace drillkit::fitting

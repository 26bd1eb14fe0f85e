#pragma once

#include <Eigen/Dense>
#include <functional>

namespace drillkit::fitting {

// The residuals r(q) of a least-squares problem and, when `jacobian` is not null, their
// Jacobian dr/dq (rows: residuals, columns: parameters), both sized by the callee.
using Residuals =
    std::function<void(const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* jacobian)>;

// A least-squares problem's normal equations at q: J^T J and J^T r, and when the problem gives
// its second derivatives, the Hessian of half the cost, J^T J + sum r_i d2r_i/dq2 (empty
// when not given).
struct NormalEquationsAt {
  Eigen::MatrixXd gram;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
};

// The same problem told by its normal equations: the sum of squared residuals at q and, when
// `at` is not null, the normal equations there (sized by the callee). For a problem of many
// residuals that can form them in one pass without keeping J.
using NormalEquations = std::function<double(const Eigen::VectorXd& q, NormalEquationsAt* at)>;

struct LeastSquaresOptions {
  int max_iterations = 200;
  double function_tolerance = 1e-12;   // stop when the cost falls by less than this share
  double parameter_tolerance = 1e-12;  // ... or each |dq_i| is this small beside |q_i|
  double gradient_tolerance = 1e-14;   // ... or max |J^T r| is this small beside the cost
  // The first step's damping, lambda of (J^T J + lambda diag(J^T J)): small for a start
  // near the optimum, where damping only slows the approach along the directions J^T J
  // holds least of (lambda grows at once where a step fails).
  double initial_lambda = 1e-3;
};

struct LeastSquaresSolution {
  Eigen::VectorXd q;
  Eigen::VectorXd residuals;  // r(q) (empty from MinimizeSumOfSquares)
  double rss = 0.0;           // sum of squared residuals at q
  // (J^T J)^-1 at q, NaN where J's columns are dependent; times rss / (m - p) it is the
  // parameters' covariance.
  Eigen::MatrixXd unscaled_covariance;
  bool full_rank = false;
  bool usable = false;  // finite cost and parameters
};

// The parameters' standard errors from `observations` residuals:
// sqrt(diag((J^T J)^-1) rss / (observations - p)), NaN for every parameter where J's columns
// are dependent (an undetermined parameter never reads as known exactly).
Eigen::VectorXd StandardErrors(const LeastSquaresSolution& solution, Eigen::Index observations);

// Minimises ||r(q)||^2 from `start` within the box [lower, upper] by Levenberg-Marquardt with
// Marquardt's diagonal scaling: each step solves (J^T J + lambda diag(J^T J)) dq = -J^T r
// for the parameters not held at a bound by the descent, is clipped to the box, and is kept when
// the cost falls, lambda shrinking by the gain ratio of Nielsen's rule and growing otherwise.
// Jacobians are the caller's (analytic), so a fit costs one Jacobian and one or two residual
// evaluations per iteration.
LeastSquaresSolution SolveLeastSquares(const Residuals& residuals,
                                       const Eigen::VectorXd& start,
                                       const Eigen::VectorXd& lower,
                                       const Eigen::VectorXd& upper,
                                       const LeastSquaresOptions& options = {});

// The same solver on the problem's normal equations (SolveLeastSquares forms them from J).
// Where they hold a Hessian that is positive definite, the step is damped Newton's on it in
// place of Gauss-Newton's J^T J (quadratic convergence where the residuals are not small);
// the covariance is J^T J's either way.
LeastSquaresSolution MinimizeSumOfSquares(const NormalEquations& normal,
                                          const Eigen::VectorXd& start,
                                          const Eigen::VectorXd& lower,
                                          const Eigen::VectorXd& upper,
                                          const LeastSquaresOptions& options = {});

// (X^T X)^-1 from the column-pivoting Householder QR of a tall X: X P = Q R gives
// P R^-1 R^-T P^T, no normal equations, so a badly scaled X loses no more digits than it
// must. The caller checks the rank.
Eigen::MatrixXd InverseGram(const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr);

// The inverse of a Gram matrix G = J^T J of few columns, scaled to unit diagonal first so that
// the rank is judged on the columns' directions, not their units: NaN, with `full_rank`
// false, when the scaled matrix's condition number passes 1e14 (J's passes 1e7).
Eigen::MatrixXd InverseOfGram(const Eigen::MatrixXd& gram, bool& full_rank);

}  // namespace drillkit::fitting

#pragma once

#include <Eigen/Dense>

namespace drillkit::regression {

// Ordinary least squares y = X beta by QR, never the normal equations, so a badly scaled
// design loses no more digits than it must: a tall design (64 rows and more, at most 4
// columns, well conditioned) by Cholesky QR twice in vector passes over its rows, any other by
// column-pivoting Householder QR, which also judges the rank.
struct LinearFit {
  Eigen::VectorXd coefficients;
  Eigen::VectorXd standard_errors;  // sqrt(diag(s^2 (X^T X)^-1)), s^2 = RSS / (n - p)
  Eigen::MatrixXd covariance;       // s^2 (X^T X)^-1
  Eigen::MatrixXd inverse_gram;     // (X^T X)^-1
  double residual_sum_of_squares = 0.0;
  double r2 = 0.0;       // 1 - RSS / sum (y - mean y)^2 (eq 5.5 in the space fitted)
  int observations = 0;  // n
  int dof = 0;           // n - p
  bool full_rank = false;
};

// Fits when X has more rows than columns; full_rank false (and the standard errors NaN)
// when its columns are dependent. The caller checks the shapes it needs (fewer than p + 2
// observations is refused by the fits of regression/, not here).
LinearFit FitLinear(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);

}  // namespace drillkit::regression

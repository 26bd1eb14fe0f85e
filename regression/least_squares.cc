#include "regression/least_squares.h"

#include <cmath>
#include <limits>
#include <optional>

#include "fitting/levenberg_marquardt.h"
#include "regression/gram_kernels.h"

namespace drillkit::regression {
namespace {

// Designs shorter than this take the pivoting QR alone (the passes gain nothing there).
constexpr Eigen::Index kTallRows = 64;
// A scaled design whose first Cholesky factor has a diagonal ratio below this is too near
// dependence for Cholesky QR: it takes the pivoting QR, which also judges its rank.
constexpr double kTallConditionFloor = 1e-6;

// The coefficients, RSS and R^2 of a full-rank tall design by Cholesky QR twice (Fukaya,
// Nakatsukasa, Yanagisawa and Yamamoto 2014): R1 from the Cholesky factor of the
// column-scaled X^T X, Q1 = X R1^-1 formed row by row only to sum Q1^T Q1 and Q1^T y, R2 its
// Cholesky factor, R = R2 R1. Q = X R^-1 is then orthonormal to rounding and the fit as
// accurate as Householder QR's while X is well conditioned; three vectorised passes over the
// rows (gram_kernels.h) where Householder makes 2p. Returns R, or nullopt when the design
// is not one for it.
std::optional<Eigen::MatrixXd> CholeskyQr2(const Eigen::MatrixXd& x,
                                           const Eigen::VectorXd& y,
                                           LinearFit& fit) {
  const auto n = x.rows(), p = x.cols();
  if (n < kTallRows || p < 1 || p > static_cast<Eigen::Index>(kMaxGramColumns)) return std::nullopt;
  TallColumns d;
  d.columns = static_cast<std::size_t>(p);
  for (Eigen::Index j = 0; j < p; ++j) d.x[j] = x.col(j).data();
  d.y = y.data();
  d.rows = static_cast<std::size_t>(n);
  const GramKernels& kernels = ActiveGramKernels();
  Eigen::MatrixXd gram(p, p);
  Eigen::VectorXd moment(p);
  double y_sum = 0.0;
  kernels.gram(d, nullptr, gram.data(), moment.data(), &y_sum);
  const Eigen::VectorXd scale = gram.diagonal().cwiseSqrt();
  if (!gram.allFinite() || !moment.allFinite() || !std::isfinite(y_sum) ||
      !(scale.array() > 0.0).all()) {
    return std::nullopt;
  }
  const Eigen::LLT<Eigen::MatrixXd> first(scale.cwiseInverse().asDiagonal() * gram *
                                          scale.cwiseInverse().asDiagonal());
  if (first.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd r1_scaled = first.matrixU();
  const Eigen::VectorXd diagonal = r1_scaled.diagonal().cwiseAbs();
  if (!(diagonal.minCoeff() > kTallConditionFloor * diagonal.maxCoeff())) return std::nullopt;
  const Eigen::MatrixXd r1 = r1_scaled * scale.asDiagonal();
  const Eigen::MatrixXd r1_inverse =
      r1.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  Eigen::MatrixXd q1_gram(p, p);
  Eigen::VectorXd q1_y(p);
  double unused_sum = 0.0;
  kernels.gram(d, r1_inverse.data(), q1_gram.data(), q1_y.data(), &unused_sum);
  const Eigen::LLT<Eigen::MatrixXd> second(q1_gram);
  if (second.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd r2 = second.matrixU();
  const Eigen::MatrixXd r = (r2 * r1).triangularView<Eigen::Upper>();
  const Eigen::VectorXd q_y = r2.transpose().triangularView<Eigen::Lower>().solve(q1_y);
  fit.coefficients = r.triangularView<Eigen::Upper>().solve(q_y);
  double total = 0.0;
  kernels.residuals(d, fit.coefficients.data(), y_sum / static_cast<double>(n),
                    &fit.residual_sum_of_squares, &total);
  fit.r2 = total > 0.0 ? 1.0 - fit.residual_sum_of_squares / total : 0.0;
  return r;
}

}  // namespace

LinearFit FitLinear(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  LinearFit fit;
  const auto n = x.rows();
  const auto p = x.cols();
  fit.observations = static_cast<int>(n);
  fit.dof = static_cast<int>(n - p);
  if (const std::optional<Eigen::MatrixXd> r = CholeskyQr2(x, y, fit)) {
    fit.full_rank = true;
    const Eigen::MatrixXd r_inverse =
        r->triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
    fit.inverse_gram = r_inverse * r_inverse.transpose();
    fit.covariance = fit.residual_sum_of_squares / fit.dof * fit.inverse_gram;
    fit.standard_errors = fit.covariance.diagonal().cwiseSqrt();
    return fit;
  }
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

#pragma once

#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "regression/rock_fits.h"

namespace drillkit::regression {

// A law made linear by logs, ln v = b0 + b1 x1 + ... (eq 5.3's ln R = ln K + x ln W + y ln N,
// table 5.4's ln P_dist = ln a + b ln W): the rows' places in the observation table, the
// design (its first column the intercept's 1), and the law's values v (R, P_dist) with their
// logs.
struct LogLinearDesign {
  std::vector<std::size_t> rows;
  Eigen::MatrixXd x;
  std::vector<double> value;
  Eigen::VectorXd ln_value;
};

// A rule of the law's own applied between the Huber rule and the influence screen (bit
// balling for R): given the design positions the Huber rule kept and those it discarded as
// outliers, it may move positions out of `keep` and reword `outliers`.
using AfterHuber = std::function<void(std::vector<int>& keep, std::vector<Discarded>& outliers)>;

// The log-linear fit with drillkit's rule: a Huber fit (IRLS, huber_k robust sigmas, the scale
// the residuals' MAD x 1.4826 floored at min_scale) discarding observations beyond
// outlier_sigma; then `after_huber`; then Cook's distance above max_cooks_distance, one at a
// time; then least squares on the rest by QR into `fit` (its parameters `names`, R^2 of eq
// 5.5 in log space, the largest leverage), and back in the law's space its R^2, AIC and
// Duan's smearing factor mean(exp(residual)). Discards are appended to fit.discarded, sorted
// by row. Returns the design positions used; `fit.skipped` says why when too few were left.
std::vector<int> FitLogLinear(const LogLinearDesign& design,
                              const std::vector<std::string>& names,
                              const FitSettings& settings,
                              LawFit& fit,
                              const AfterHuber& after_huber = {});

}  // namespace drillkit::regression

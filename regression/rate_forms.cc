#include "regression/rate_forms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/parallel.h"
#include "fitting/levenberg_marquardt.h"
#include "regression/fit_support.h"
#include "regression/least_squares.h"
#include "regression/rate_law_kernels.h"

namespace drillkit::regression {

namespace {

// A law's sum of squared residuals at q and, when `at` is not null, J^T J, J^T r and the
// Hessian: one pass over the observations in the active target's vector lanes
// (regression/rate_law_kernels.h), J (as long as the table) never kept.
double NormalEquationsOf(RateLaw law,
                         const RateColumns& c,
                         const Eigen::VectorXd& q,
                         fitting::NormalEquationsAt* at) {
  const RateLawSums sums = ActiveRateLawKernels().For(law);
  if (at == nullptr) return sums(c, q.data(), {});
  const auto p = q.size();
  at->gram.resize(p, p);
  at->gradient.resize(p);
  at->hessian.resize(p, p);
  return sums(c, q.data(), {at->gram.data(), at->gradient.data(), at->hessian.data()});
}

// R-space least squares for a law R = f(W, N; q) from `q`, by Levenberg-Marquardt on the
// law's own Jacobian: the estimates and standard errors (the covariance scaled by the
// residual variance; NaN where the Jacobian is rank-deficient), or false when unusable.
bool RSpaceSolve(
    RateLaw law, const RateColumns& c, Eigen::VectorXd& q, Eigen::VectorXd& se, double& rss) {
  fitting::LeastSquaresOptions options;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  options.initial_lambda = 1e-9;
  const fitting::LeastSquaresSolution solution = fitting::MinimizeSumOfSquares(
      [&](const Eigen::VectorXd& at, fitting::NormalEquationsAt* normal) {
        return NormalEquationsOf(law, c, at, normal);
      },
      q, Eigen::VectorXd::Constant(q.size(), -INFINITY),
      Eigen::VectorXd::Constant(q.size(), INFINITY), options);
  if (!solution.usable) return false;
  q = solution.q;
  rss = solution.rss;
  se = fitting::StandardErrors(solution, static_cast<Eigen::Index>(c.size));
  return true;
}

// A law fitted in R space from `start`: its estimates, R^2 (beside R's sum of squares about
// its mean, `total`) and AIC, or why not.
LawFit RSpaceFit(RateLaw law,
                 const std::string& form,
                 const std::vector<std::string>& names,
                 Eigen::VectorXd q,
                 const RateColumns& c,
                 double total) {
  LawFit fit;
  fit.form = form;
  Eigen::VectorXd se;
  double rss = 0.0;
  if (!RSpaceSolve(law, c, q, se, rss)) {
    fit.skipped = "the R-space solve did not converge";
    return fit;
  }
  const auto p = static_cast<int>(q.size());
  const std::size_t n = c.size;
  fit.parameters = Estimates(names, q, se, static_cast<int>(n) - p);
  fit.observations = static_cast<int>(n);
  fit.r2 = fit.r2_linear = total > 0.0 ? 1.0 - rss / total : 0.0;
  fit.aic = Aic(rss, n, static_cast<std::size_t>(p));
  if (!se.allFinite()) {
    // A term that vanishes at the optimum (Warren's a / N^b W^2 when the data want R = N / c)
    // leaves its parameters undetermined: the R^2 is the form's best, its parameters not.
    fit.notes.push_back(form +
                        ": the parameters are not determined apart at the optimum (its "
                        "Jacobian's columns are dependent; standard errors NaN), only its R^2");
  }
  return fit;
}

// Eq 3.17: R = k W^2 N, linear in k, by least squares through the origin.
LawFit Maurer(const RateSample& s) {
  LawFit maurer;
  maurer.form = "R = k W^2 N (Maurer, perfect cleaning)";
  const auto rows = static_cast<Eigen::Index>(s.r.size());
  const Eigen::Map<const Eigen::ArrayXd> w(s.w.data(), rows), n(s.n.data(), rows);
  const LinearFit f =
      FitLinear((w.square() * n).matrix(), Eigen::Map<const Eigen::VectorXd>(s.r.data(), rows));
  maurer.parameters = Estimates({"k"}, f.coefficients, f.standard_errors, f.dof);
  maurer.observations = f.observations;
  maurer.r2 = maurer.r2_linear = f.r2;
  maurer.aic = Aic(f.residual_sum_of_squares, s.r.size(), 1);
  return maurer;
}

}  // namespace

RateFormPieces::RateFormPieces(const RateSample& sample, const PowerLawEstimates& log_fit)
    : sample_(sample),
      log_fit_(log_fit),
      columns_{sample.r.data(), sample.ln_w.data(), sample.ln_n.data(), nullptr,
               nullptr,         sample.r.size()},
      total_(SumOfSquaresAboutMean(sample.r)) {}

void RateFormPieces::Fit(std::size_t piece) {
  const double ln_k = log_fit_.ln_k.value, x = log_fit_.x.value;
  switch (piece) {
    case 0: {
      // Warren's form, the one that reads 1/N and 1/W^2, starts from b = 1, where
      // 1/R = a / (N W^2) + c / N is linear.
      const auto rows = static_cast<Eigen::Index>(sample_.r.size());
      const Eigen::ArrayXd inverse_n =
          Eigen::Map<const Eigen::ArrayXd>(sample_.n.data(), rows).inverse();
      const Eigen::ArrayXd inverse_w2 =
          Eigen::Map<const Eigen::ArrayXd>(sample_.w.data(), rows).square().inverse();
      Eigen::MatrixXd xw(rows, 2);
      xw.col(0) = inverse_n * inverse_w2;
      xw.col(1) = inverse_n;
      const Eigen::VectorXd yw = Eigen::Map<const Eigen::ArrayXd>(sample_.r.data(), rows).inverse();
      const Eigen::VectorXd start = FitLinear(xw, yw).coefficients;
      RateColumns c = columns_;
      c.inverse_n = inverse_n.data(), c.inverse_w2 = inverse_w2.data();
      warren_ = RSpaceFit(RateLaw::kWarren, "R = (a / (N^b W^2) + c / N)^-1 (Warren)",
                          {"ln_a", "b", "ln_c"},
                          Eigen::Vector3d(std::log(std::max(start(0), 1e-12)), 1.0,
                                          std::log(std::max(start(1), 1e-12))),
                          c, total_);
      return;
    }
    case 1:
      cunningham_ = RSpaceFit(RateLaw::kCunningham, "R = c W^x N (Cunningham)", {"ln_c", "x"},
                              Eigen::Vector2d(ln_k, x), columns_, total_);
      return;
    case 2:
      power_law_ = RSpaceFit(RateLaw::kPowerLaw, "R = K W^x N^y (R space)", {"ln_K", "x", "y"},
                             Eigen::Vector3d(ln_k, x, log_fit_.y->value), columns_, total_);
      return;
    case 3:
      maurer_ = Maurer(sample_);
      return;
    default:
      throw std::logic_error("RateFormPieces::Fit of piece " + std::to_string(piece));
  }
}

RateForms RateFormPieces::Take() {
  RateForms out;
  out.power_law = std::move(power_law_);
  out.alternatives = {std::move(maurer_), std::move(cunningham_), std::move(warren_)};
  double best = out.power_law.ok() ? out.power_law.aic : INFINITY;
  out.best_form = out.power_law.ok() ? out.power_law.form : "";
  for (const LawFit& a : out.alternatives) {
    if (a.ok() && a.aic < best) best = a.aic, out.best_form = a.form;
  }
  return out;
}

RateForms FitRateForms(const RateSample& sample, const PowerLawEstimates& log_fit, int threads) {
  RateFormPieces pieces(sample, log_fit);
  ForEachIndex(RateFormPieces::kCount, threads, [&](std::size_t i) { pieces.Fit(i); });
  return pieces.Take();
}

}  // namespace drillkit::regression

#include "regression/rate_forms.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/vector_exp.h"
#include "fitting/levenberg_marquardt.h"
#include "regression/fit_support.h"
#include "regression/least_squares.h"

namespace drillkit::regression {
namespace {

// The observations of an R-space fit: R and what the laws take of W and N, as arrays.
struct Columns {
  Eigen::ArrayXd r, ln_w, ln_n, inverse_n, inverse_w2;
};

// A run of consecutive observations of Columns, without a copy.
struct Slice {
  Eigen::Ref<const Eigen::ArrayXd> r, ln_w, ln_n, inverse_n, inverse_w2;
};

// e^x of every element in place, in the active target's vector lanes (core/vector_exp.h):
// these are the fit's only transcendental evaluations of a row, and took a fifth of the
// whole rock fit by libm one at a time.
void ExpInPlace(Eigen::Ref<Eigen::ArrayXd> x) {
  drillkit::ExpInPlace({x.data(), static_cast<std::size_t>(x.size())});
}

// Each law gives f = R(W, N; q) for a slice's observations and, when `derivatives`, the
// residuals' Jacobian d(R - f)/dq = -df/dq in the columns of `jacobian`, all into storage the
// caller keeps (no temporaries).
struct PowerLaw {  // R = e^q0 W^q1 N^q2 (eq 5.2)
  static void Eval(const Eigen::VectorXd& q,
                   const Slice& c,
                   Eigen::Ref<Eigen::ArrayXd> f,
                   bool derivatives,
                   Eigen::Ref<Eigen::MatrixXd> jacobian) {
    f = q(0) + q(1) * c.ln_w + q(2) * c.ln_n;
    ExpInPlace(f);
    if (!derivatives) return;
    jacobian.col(0) = -f.matrix();
    jacobian.col(1) = -(f * c.ln_w).matrix();
    jacobian.col(2) = -(f * c.ln_n).matrix();
  }
};
struct Cunningham {  // R = c W^x N (eq 3.19, 1 / 0.424 sigma_d as c): q = (ln c, x)
  static void Eval(const Eigen::VectorXd& q,
                   const Slice& c,
                   Eigen::Ref<Eigen::ArrayXd> f,
                   bool derivatives,
                   Eigen::Ref<Eigen::MatrixXd> jacobian) {
    f = q(0) + q(1) * c.ln_w + c.ln_n;
    ExpInPlace(f);
    if (!derivatives) return;
    jacobian.col(0) = -f.matrix();
    jacobian.col(1) = -(f * c.ln_w).matrix();
  }
};
struct Warren {  // R = (a / (N^b W^2) + c / N)^-1 (eq 3.21, S and D absorbed): q = (ln a, b, ln c)
  static void Eval(const Eigen::VectorXd& q,
                   const Slice& c,
                   Eigen::Ref<Eigen::ArrayXd> f,
                   bool derivatives,
                   Eigen::Ref<Eigen::MatrixXd> jacobian) {
    // R = 1 / (A + C), A = e^q0 W^-2 e^(-q1 ln N), C = e^q2 / N; dR/dq0 = -A R^2,
    // dR/dq1 = A ln N R^2, dR/dq2 = -C R^2. A waits in the Jacobian's first column.
    const double e0 = std::exp(q(0)), e2 = std::exp(q(2));
    f = -q(1) * c.ln_n;
    ExpInPlace(f);
    if (!derivatives) {
      f = (e0 * c.inverse_w2 * f + e2 * c.inverse_n).inverse();
      return;
    }
    auto a = jacobian.col(0).array();
    a = e0 * c.inverse_w2 * f;
    f = (a + e2 * c.inverse_n).inverse();
    jacobian.col(1) = -(a * c.ln_n * f.square()).matrix();
    jacobian.col(2) = (e2 * c.inverse_n * f.square()).matrix();
    a = a * f.square();
  }
};

// A law's sum of squared residuals at q and, when `gram` is not null, J^T J and J^T r: in one
// pass over the observations, a slice at a time small enough to stay in cache, so that J
// (as long as the table) is never kept.
template <typename Law>
double NormalEquationsOf(const Columns& c,
                         const Eigen::VectorXd& q,
                         Eigen::MatrixXd* gram,
                         Eigen::VectorXd* gradient) {
  constexpr Eigen::Index kSlice = 512;
  const Eigen::Index n = c.r.size(), p = q.size();
  Eigen::ArrayXd f(kSlice), r(kSlice);
  Eigen::MatrixXd jacobian(kSlice, p);
  if (gram != nullptr) gram->setZero(p, p), gradient->setZero(p);
  double cost = 0.0;
  for (Eigen::Index at = 0; at < n; at += kSlice) {
    const Eigen::Index m = std::min(kSlice, n - at);
    const Slice slice{c.r.segment(at, m), c.ln_w.segment(at, m), c.ln_n.segment(at, m),
                      c.inverse_n.segment(at, m), c.inverse_w2.segment(at, m)};
    Law::Eval(q, slice, f.head(m), gram != nullptr, jacobian.topRows(m));
    r.head(m) = slice.r - f.head(m);
    cost += r.head(m).square().sum();
    if (gram != nullptr) {
      // Column by column: p(p + 1)/2 + p dot products beat a general product of a
      // slice-by-p matrix (its packing costs more than the sums).
      for (Eigen::Index i = 0; i < p; ++i) {
        const auto column = jacobian.col(i).head(m);
        (*gradient)(i) += column.dot(r.head(m).matrix());
        for (Eigen::Index j = 0; j <= i; ++j) (*gram)(i, j) += column.dot(jacobian.col(j).head(m));
      }
    }
  }
  for (Eigen::Index i = 0; gram != nullptr && i < p; ++i) {
    for (Eigen::Index j = i + 1; j < p; ++j) (*gram)(i, j) = (*gram)(j, i);
  }
  return cost;
}

// R-space least squares for a law R = f(W, N; q) from `q`, by Levenberg-Marquardt on the
// law's own Jacobian: the estimates and standard errors (the covariance scaled by the
// residual variance; NaN where the Jacobian is rank-deficient), or false when unusable.
template <typename Law>
bool RSpaceSolve(const Columns& c, Eigen::VectorXd& q, Eigen::VectorXd& se, double& rss) {
  fitting::LeastSquaresOptions options;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  const fitting::LeastSquaresSolution solution = fitting::MinimizeSumOfSquares(
      [&](const Eigen::VectorXd& at, Eigen::MatrixXd* gram, Eigen::VectorXd* gradient) {
        return NormalEquationsOf<Law>(c, at, gram, gradient);
      },
      q, Eigen::VectorXd::Constant(q.size(), -INFINITY),
      Eigen::VectorXd::Constant(q.size(), INFINITY), options);
  if (!solution.usable) return false;
  q = solution.q;
  rss = solution.rss;
  se = fitting::StandardErrors(solution, c.r.size());
  return true;
}

// A law fitted in R space from `start`: its estimates, R^2 and AIC, or why not.
template <typename Law>
LawFit RSpaceFit(const std::string& form,
                 const std::vector<std::string>& names,
                 Eigen::VectorXd q,
                 const Columns& c,
                 const std::vector<double>& r) {
  LawFit fit;
  fit.form = form;
  Eigen::VectorXd se;
  double rss = 0.0;
  if (!RSpaceSolve<Law>(c, q, se, rss)) {
    fit.skipped = "the R-space solve did not converge";
    return fit;
  }
  const auto p = static_cast<int>(q.size());
  fit.parameters = Estimates(names, q, se, static_cast<int>(r.size()) - p);
  fit.observations = static_cast<int>(r.size());
  fit.r2 = fit.r2_linear = R2(rss, r);
  fit.aic = Aic(rss, r.size(), static_cast<std::size_t>(p));
  return fit;
}

// Eq 3.17: R = k W^2 N, linear in k, by its normal equation.
LawFit Maurer(const std::vector<double>& w,
              const std::vector<double>& n,
              const std::vector<double>& r) {
  LawFit maurer;
  maurer.form = "R = k W^2 N (Maurer, perfect cleaning)";
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double f = w[i] * w[i] * n[i];
    num += r[i] * f, den += f * f;
  }
  const double k = num / den;
  double rss = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) rss += std::pow(r[i] - k * w[i] * w[i] * n[i], 2);
  const double se_k = std::sqrt(rss / std::max<double>(1.0, r.size() - 1.0) / den);
  maurer.parameters = Estimates({"k"}, Eigen::VectorXd::Constant(1, k),
                                Eigen::VectorXd::Constant(1, se_k), static_cast<int>(r.size()) - 1);
  maurer.observations = static_cast<int>(r.size());
  maurer.r2 = maurer.r2_linear = R2(rss, r);
  maurer.aic = Aic(rss, r.size(), 1);
  return maurer;
}

}  // namespace

RateForms FitRateForms(const std::vector<double>& w,
                       const std::vector<double>& n,
                       const std::vector<double>& r,
                       const PowerLawEstimates& log_fit) {
  RateForms out;
  const auto rows = static_cast<Eigen::Index>(r.size());
  Columns c;
  c.r = Eigen::Map<const Eigen::ArrayXd>(r.data(), rows);
  c.ln_w.resize(rows), c.ln_n.resize(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    c.ln_w(i) = std::log(w[static_cast<std::size_t>(i)]);
    c.ln_n(i) = std::log(n[static_cast<std::size_t>(i)]);
  }
  c.inverse_n = Eigen::Map<const Eigen::ArrayXd>(n.data(), rows).inverse();
  c.inverse_w2 = Eigen::Map<const Eigen::ArrayXd>(w.data(), rows).square().inverse();
  const double ln_k = log_fit.ln_k.value, x = log_fit.x.value;
  out.power_law = RSpaceFit<PowerLaw>("R = K W^x N^y (R space)", {"ln_K", "x", "y"},
                                      Eigen::Vector3d(ln_k, x, log_fit.y->value), c, r);
  out.alternatives.push_back(Maurer(w, n, r));
  out.alternatives.push_back(RSpaceFit<Cunningham>("R = c W^x N (Cunningham)", {"ln_c", "x"},
                                                   Eigen::Vector2d(ln_k, x), c, r));
  // Warren's form starts from b = 1, where 1/R = a / (N W^2) + c / N is linear.
  Eigen::MatrixXd xw(static_cast<Eigen::Index>(r.size()), 2);
  Eigen::VectorXd yw(static_cast<Eigen::Index>(r.size()));
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    xw(row, 0) = 1.0 / (n[i] * w[i] * w[i]);
    xw(row, 1) = 1.0 / n[i];
    yw(row) = 1.0 / r[i];
  }
  const Eigen::VectorXd start = FitLinear(xw, yw).coefficients;
  out.alternatives.push_back(
      RSpaceFit<Warren>("R = (a / (N^b W^2) + c / N)^-1 (Warren)", {"ln_a", "b", "ln_c"},
                        Eigen::Vector3d(std::log(std::max(start(0), 1e-12)), 1.0,
                                        std::log(std::max(start(1), 1e-12))),
                        c, r));
  double best = out.power_law.ok() ? out.power_law.aic : INFINITY;
  out.best_form = out.power_law.ok() ? out.power_law.form : "";
  for (const LawFit& a : out.alternatives) {
    if (a.ok() && a.aic < best) best = a.aic, out.best_form = a.form;
  }
  return out;
}

}  // namespace drillkit::regression

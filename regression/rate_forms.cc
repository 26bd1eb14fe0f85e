#include "regression/rate_forms.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "fitting/quiet_ceres.h"
#include "regression/fit_support.h"
#include "regression/least_squares.h"

namespace drillkit::regression {
namespace {

// Every observation's residual R - f(W, N; q) in one cost function (one residual block of
// n residuals, not n blocks: Ceres' per-block overhead would dominate a 1e5-row fit).
template <typename Law>
struct LawResiduals {
  const std::vector<double>* w;
  const std::vector<double>* n;
  const std::vector<double>* r;
  template <typename T>
  bool operator()(T const* const* q, T* out) const {
    for (std::size_t i = 0; i < r->size(); ++i)
      out[i] = T((*r)[i]) - Law::Eval(q[0], T((*w)[i]), T((*n)[i]));
    return true;
  }
};

// R-space least squares with Ceres for a law R = f(W, N; p): parameters start at `p`,
// standard errors from the covariance scaled by the residual variance.
template <typename Law, int P>
bool CeresFit(const std::vector<double>& w,
              const std::vector<double>& n,
              const std::vector<double>& r,
              std::array<double, P>& p,
              std::array<double, P>& se,
              double& rss) {
  using Residuals = LawResiduals<Law>;
  fitting::SilenceCeres();
  ceres::Problem problem;
  auto* cost = new ceres::DynamicAutoDiffCostFunction<Residuals, P>(new Residuals{&w, &n, &r});
  cost->AddParameterBlock(P);
  cost->SetNumResiduals(static_cast<int>(r.size()));
  problem.AddResidualBlock(cost, nullptr, p.data());
  // A rank-deficient covariance gives NaN standard errors, in the fit itself.
  ceres::Solver::Options options = fitting::QuietSolverOptions();
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return false;
  rss = 2.0 * summary.final_cost;
  ceres::Covariance covariance(fitting::DenseCovariance());
  std::vector<std::pair<const double*, const double*>> blocks = {{p.data(), p.data()}};
  std::array<double, P * P> c{};
  if (covariance.Compute(blocks, &problem) &&
      covariance.GetCovarianceBlock(p.data(), p.data(), c.data())) {
    const double variance = rss / std::max<double>(1.0, static_cast<double>(r.size()) - P);
    for (int i = 0; i < P; ++i) se[i] = std::sqrt(std::max(0.0, variance * c[i * P + i]));
  } else {
    se.fill(std::nan(""));
  }
  return true;
}

struct PowerLaw {  // R = e^q0 W^q1 N^q2 (eq 5.2)
  template <typename T>
  static T Eval(const T* q, T w, T n) {
    return exp(q[0] + q[1] * log(w) + q[2] * log(n));
  }
};
struct Cunningham {  // R = c W^x N (eq 3.19, 1 / 0.424 sigma_d as c): q = (ln c, x)
  template <typename T>
  static T Eval(const T* q, T w, T n) {
    return exp(q[0] + q[1] * log(w)) * n;
  }
};
struct Warren {  // R = (a / (N^b W^2) + c / N)^-1 (eq 3.21, S and D absorbed): q = (ln a, b, ln c)
  template <typename T>
  static T Eval(const T* q, T w, T n) {
    return T(1.0) / (exp(q[0]) / (pow(n, q[1]) * w * w) + exp(q[2]) / n);
  }
};

// A law fitted in R space from `start`: its estimates, R^2 and AIC, or why not.
template <typename Law, int P>
LawFit RSpaceFit(const std::string& form,
                 const std::vector<std::string>& names,
                 std::array<double, P> q,
                 const std::vector<double>& w,
                 const std::vector<double>& n,
                 const std::vector<double>& r) {
  LawFit fit;
  fit.form = form;
  std::array<double, P> se{};
  double rss = 0.0;
  if (!CeresFit<Law, P>(w, n, r, q, se, rss)) {
    fit.skipped = "the R-space solve did not converge";
    return fit;
  }
  fit.parameters =
      Estimates(names, Eigen::Map<const Eigen::VectorXd>(q.data(), P),
                Eigen::Map<const Eigen::VectorXd>(se.data(), P), static_cast<int>(r.size()) - P);
  fit.observations = static_cast<int>(r.size());
  fit.r2 = fit.r2_linear = R2(rss, r);
  fit.aic = Aic(rss, r.size(), P);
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
  const double ln_k = log_fit.ln_k.value, x = log_fit.x.value;
  out.power_law = RSpaceFit<PowerLaw, 3>("R = K W^x N^y (R space)", {"ln_K", "x", "y"},
                                         {ln_k, x, log_fit.y->value}, w, n, r);
  out.alternatives.push_back(Maurer(w, n, r));
  out.alternatives.push_back(
      RSpaceFit<Cunningham, 2>("R = c W^x N (Cunningham)", {"ln_c", "x"}, {ln_k, x}, w, n, r));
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
  out.alternatives.push_back(RSpaceFit<Warren, 3>(
      "R = (a / (N^b W^2) + c / N)^-1 (Warren)", {"ln_a", "b", "ln_c"},
      {std::log(std::max(start(0), 1e-12)), 1.0, std::log(std::max(start(1), 1e-12))}, w, n, r));
  double best = out.power_law.ok() ? out.power_law.aic : INFINITY;
  out.best_form = out.power_law.ok() ? out.power_law.form : "";
  for (const LawFit& a : out.alternatives) {
    if (a.ok() && a.aic < best) best = a.aic, out.best_form = a.form;
  }
  return out;
}

}  // namespace drillkit::regression

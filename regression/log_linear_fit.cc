#include "regression/log_linear_fit.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/vector_exp.h"
#include "regression/fit_support.h"
#include "regression/gram_kernels.h"
#include "regression/least_squares.h"

namespace drillkit::regression {
namespace {

Eigen::MatrixXd Rows(const Eigen::MatrixXd& m, const std::vector<int>& keep) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(keep.size()), m.cols());
  for (std::size_t i = 0; i < keep.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = m.row(keep[i]);
  return out;
}

Eigen::VectorXd Rows(const Eigen::VectorXd& v, const std::vector<int>& keep) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(keep.size()));
  for (std::size_t i = 0; i < keep.size(); ++i) out(static_cast<Eigen::Index>(i)) = v(keep[i]);
  return out;
}

// Huber IRLS on the design, then the observations beyond outlier_sigma robust sigmas:
// returns the positions (in the design) kept, appending the others to `discarded`, and
// leaves the unweighted fit of every row in `unweighted_fit` (when there was one).
std::vector<int> RobustKeep(const LogLinearDesign& d,
                            const Eigen::VectorXd& y,
                            const FitSettings& s,
                            std::vector<Discarded>& discarded,
                            std::optional<LinearFit>& unweighted_fit) {
  const auto n = d.x.rows();
  std::vector<int> all(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = static_cast<int>(i);
  if (n <= d.x.cols() + 1) return all;  // no residual scale to judge by
  unweighted_fit = FitLinear(d.x, y);
  const Eigen::VectorXd& unweighted = unweighted_fit->coefficients;
  Eigen::VectorXd beta = unweighted;
  double scale = s.min_scale;
  Eigen::VectorXd residual = y - d.x * beta;  // at beta
  std::vector<double> r(static_cast<std::size_t>(n));
  for (int iteration = 0; iteration < 100; ++iteration) {
    std::copy(residual.data(), residual.data() + n, r.begin());
    const double centre = Median(r);
    for (double& v : r) v = std::abs(v - centre);
    scale = std::max(1.4826 * Median(r), s.min_scale);
    const double bound = s.huber_k * scale;
    // Every weight 1 is the unweighted fit again, to the bit: beta, when it is that fit.
    const bool all_one = residual.cwiseAbs().maxCoeff() <= bound;
    if (all_one && beta == unweighted) break;
    Eigen::VectorXd next = unweighted;
    if (!all_one) {
      const Eigen::VectorXd root_w = residual.unaryExpr([bound](double e) {
        const double a = std::abs(e);
        return a <= bound ? 1.0 : std::sqrt(bound / a);
      });
      next = FitLinear(root_w.asDiagonal() * d.x, root_w.asDiagonal() * y).coefficients;
    }
    const bool converged = (next - beta).norm() <= 1e-12 * (1.0 + beta.norm());
    beta = next;
    residual = y - d.x * beta;
    if (converged) break;
  }
  std::vector<int> keep;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sigmas = std::abs(residual(i)) / scale;
    if (sigmas > s.outlier_sigma) {
      discarded.push_back(
          {d.rows[static_cast<std::size_t>(i)],
           "outlier: residual " + Number(sigmas, 2) + " robust sigmas from the Huber fit"});
    } else {
      keep.push_back(static_cast<int>(i));
    }
  }
  return keep;
}

// The rows a fit is of: the whole design, or a copy of the rows kept.
struct FitRows {
  const Eigen::MatrixXd* whole = nullptr;
  Eigen::MatrixXd subset;
  const Eigen::MatrixXd& X() const { return whole != nullptr ? *whole : subset; }
};

// A fit with its largest hat value h_i = x_i^T (X^T X)^-1 x_i.
struct ScreenedFit {
  FitRows rows;
  LinearFit fit;
  double max_leverage = 0.0;
};

// The largest Cook's distance of a full-rank fit and where it is, with the largest hat value
// (GramKernels::influence, one vectorised pass over the rows).
Influence InfluenceOf(const Eigen::MatrixXd& x,
                      const Eigen::VectorXd& y,
                      const LinearFit& f,
                      double s2) {
  if (x.cols() > static_cast<Eigen::Index>(kMaxGramColumns)) {
    throw std::logic_error("a log-linear design of more than 4 columns");
  }
  TallColumns d;
  d.columns = static_cast<std::size_t>(x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) d.x[j] = x.col(j).data();
  d.y = y.data();
  d.rows = static_cast<std::size_t>(x.rows());
  return ActiveGramKernels().influence(d, f.coefficients.data(), f.inverse_gram.data(), s2);
}

// Cook's distance on the kept rows, the largest beyond the bound discarded and the fit redone
// until none is beyond it (or too few would be left for a residual scale). Returns the last
// fit when it is of the rows kept and of full rank. `whole_fit`, when given, is the fit of
// every row of the design (kept while `keep` holds them all).
std::optional<ScreenedFit> InfluenceScreen(const LogLinearDesign& d,
                                           const Eigen::VectorXd& y_all,
                                           const FitSettings& s,
                                           std::vector<int>& keep,
                                           std::vector<Discarded>& discarded,
                                           std::optional<LinearFit> whole_fit) {
  const auto p = d.x.cols();
  while (static_cast<Eigen::Index>(keep.size()) > p + 2) {
    const bool whole = static_cast<Eigen::Index>(keep.size()) == d.x.rows();
    FitRows rows;
    if (whole) {
      rows.whole = &d.x;
    } else {
      rows.subset = Rows(d.x, keep);
    }
    const Eigen::VectorXd y_kept = whole ? Eigen::VectorXd() : Rows(y_all, keep);
    const Eigen::VectorXd& y = whole ? y_all : y_kept;
    LinearFit f = whole && whole_fit ? std::move(*whole_fit) : FitLinear(rows.X(), y);
    whole_fit.reset();
    if (!f.full_rank) return std::nullopt;
    const double s2 =
        std::max(f.residual_sum_of_squares / static_cast<double>(f.dof), s.min_scale * s.min_scale);
    const Influence influence = InfluenceOf(rows.X(), y, f, s2);
    if (!(influence.worst_d > s.max_cooks_distance)) {
      return ScreenedFit{std::move(rows), std::move(f), influence.max_h};
    }
    discarded.push_back({d.rows[static_cast<std::size_t>(keep[influence.worst])],
                         "high influence: Cook's distance " + Number(influence.worst_d, 3) +
                             " (leverage " + Number(influence.worst_h, 3) + "), above " +
                             Number(s.max_cooks_distance)});
    keep.erase(keep.begin() + static_cast<long>(influence.worst));
  }
  return std::nullopt;
}

}  // namespace

std::vector<int> FitLogLinear(const LogLinearDesign& d,
                              const std::vector<std::string>& names,
                              const FitSettings& s,
                              LawFit& fit,
                              const AfterHuber& after_huber) {
  const auto p = static_cast<std::size_t>(d.x.cols());
  const Eigen::VectorXd& y = d.ln_value;
  std::vector<Discarded> outliers;
  std::optional<LinearFit> whole_fit;
  std::vector<int> keep = RobustKeep(d, y, s, outliers, whole_fit);
  if (after_huber) after_huber(keep, outliers);
  fit.discarded.insert(fit.discarded.end(), outliers.begin(), outliers.end());
  std::optional<ScreenedFit> screened =
      InfluenceScreen(d, y, s, keep, fit.discarded, std::move(whole_fit));
  std::sort(fit.discarded.begin(), fit.discarded.end(),
            [](const Discarded& a, const Discarded& b) { return a.row < b.row; });
  if (TooFew(fit, keep.size(), p)) return {};
  if (!screened) {
    FitRows rows;
    rows.subset = Rows(d.x, keep);
    LinearFit f = FitLinear(rows.subset, Rows(y, keep));
    const double max_leverage =
        f.full_rank ? InfluenceOf(rows.subset, Rows(y, keep), f, 1.0).max_h : 0.0;
    screened = ScreenedFit{std::move(rows), std::move(f), max_leverage};
  }
  const LinearFit& f = screened->fit;
  fit.max_leverage = screened->max_leverage;
  fit.parameters = Estimates(names, f.coefficients, f.standard_errors, f.dof);
  fit.r2 = f.r2;  // eq 5.5: (p A^T Y - n Ybar^2) / (Y^T Y - n Ybar^2) is this R^2
  fit.observations = f.observations;
  fit.residual_sd = f.dof > 0 ? std::sqrt(f.residual_sum_of_squares / f.dof) : 0.0;
  // Back in the law's space: its own R^2 and AIC, and Duan's smearing factor (the log fit
  // estimates the median, E[v] = smearing x the law).
  std::vector<double> values;
  values.reserve(keep.size());
  for (const int k : keep) values.push_back(d.value[static_cast<std::size_t>(k)]);
  Eigen::ArrayXd law = (screened->rows.X() * f.coefficients).array();
  ExpInPlace({law.data(), static_cast<std::size_t>(law.size())});
  const Eigen::Map<const Eigen::ArrayXd> v(values.data(), static_cast<Eigen::Index>(values.size()));
  const double rss = (v - law).square().sum();
  fit.smearing = (v / law).mean();
  fit.r2_linear = R2(rss, values);
  fit.aic = Aic(rss, values.size(), p);
  return keep;
}

}  // namespace drillkit::regression

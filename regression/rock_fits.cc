#include "regression/rock_fits.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "fitting/quiet_ceres.h"
#include "regression/least_squares.h"

namespace drillkit::regression {
namespace {

std::string Percent(double fraction) {
  std::ostringstream text;
  text.precision(0);
  text << std::fixed << 100.0 * fraction << " %";
  return text.str();
}

std::string Number(double v, int digits = 3) {
  std::ostringstream text;
  text.precision(digits);
  text << v;
  return text.str();
}

double Median(std::vector<double> v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
}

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

std::vector<Estimate> Estimates(const std::vector<std::string>& names,
                                const Eigen::VectorXd& value,
                                const Eigen::VectorXd& se,
                                int dof) {
  std::vector<Estimate> out;
  const double t = StudentT95(dof);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    out.push_back({names[i], value(k), se(k), value(k) - t * se(k), value(k) + t * se(k)});
  }
  return out;
}

// A linear design with its rows' places in the observation table.
struct Design {
  std::vector<std::size_t> rows;
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};

// Huber IRLS on the design, then the observations beyond outlier_sigma robust sigmas:
// returns the positions (in the design) kept, appending the others to `discarded`.
std::vector<int> RobustKeep(const Design& d,
                            const FitSettings& s,
                            std::vector<Discarded>& discarded) {
  const auto n = d.x.rows();
  std::vector<int> all(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = static_cast<int>(i);
  if (n <= d.x.cols() + 1) return all;  // no residual scale to judge by
  Eigen::VectorXd beta = FitLinear(d.x, d.y).coefficients;
  double scale = s.min_scale;
  Eigen::VectorXd residual;
  for (int iteration = 0; iteration < 100; ++iteration) {
    residual = d.y - d.x * beta;
    std::vector<double> r(residual.data(), residual.data() + n);
    const double centre = Median(r);
    for (double& v : r) v = std::abs(v - centre);
    scale = std::max(1.4826 * Median(r), s.min_scale);
    Eigen::VectorXd root_w(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = std::abs(residual(i));
      root_w(i) = std::sqrt(a <= s.huber_k * scale ? 1.0 : s.huber_k * scale / a);
    }
    const Eigen::VectorXd next =
        FitLinear(root_w.asDiagonal() * d.x, root_w.asDiagonal() * d.y).coefficients;
    const bool converged = (next - beta).norm() <= 1e-12 * (1.0 + beta.norm());
    beta = next;
    if (converged) break;
  }
  residual = d.y - d.x * beta;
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

// The hat values h_i = diag(X (X^T X)^-1 X^T) of a full-column-rank design, from its thin QR:
// h_i is the squared norm of row i of Q.
Eigen::VectorXd HatValues(const Eigen::MatrixXd& x) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(x.rows(), x.cols());
  return q.rowwise().squaredNorm();
}

// Cook's distance on the kept rows, the largest beyond the bound discarded and the fit redone
// until none is beyond it (or too few would be left for a residual scale).
void InfluenceScreen(const Design& d,
                     const FitSettings& s,
                     std::vector<int>& keep,
                     std::vector<Discarded>& discarded) {
  const auto p = d.x.cols();
  while (static_cast<Eigen::Index>(keep.size()) > p + 2) {
    const Eigen::MatrixXd x = Rows(d.x, keep);
    const Eigen::VectorXd y = Rows(d.y, keep);
    const LinearFit f = FitLinear(x, y);
    if (!f.full_rank) return;
    const Eigen::VectorXd h = HatValues(x);
    const Eigen::VectorXd e = y - x * f.coefficients;
    const double s2 =
        std::max(f.residual_sum_of_squares / static_cast<double>(f.dof), s.min_scale * s.min_scale);
    Eigen::Index worst = 0;
    double worst_d = -1.0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const double cook =
          e(i) * e(i) * h(i) / (static_cast<double>(p) * s2 * std::pow(1.0 - h(i), 2));
      if (cook > worst_d) worst_d = cook, worst = i;
    }
    if (!(worst_d > s.max_cooks_distance)) return;
    discarded.push_back({d.rows[static_cast<std::size_t>(keep[static_cast<std::size_t>(worst)])],
                         "high influence: Cook's distance " + Number(worst_d, 3) + " (leverage " +
                             Number(h(worst), 3) + "), above " + Number(s.max_cooks_distance)});
    keep.erase(keep.begin() + worst);
  }
}

// Fills `fit` from ordinary least squares on the kept rows.
void FinishLinear(const Design& d,
                  const std::vector<int>& keep,
                  const std::vector<std::string>& names,
                  LawFit& fit) {
  const LinearFit f = FitLinear(Rows(d.x, keep), Rows(d.y, keep));
  if (f.full_rank) fit.max_leverage = HatValues(Rows(d.x, keep)).maxCoeff();
  fit.parameters = Estimates(names, f.coefficients, f.standard_errors, f.dof);
  fit.r2 = f.r2;  // eq 5.5: (p A^T Y - n Ybar^2) / (Y^T Y - n Ybar^2) is this R^2
  fit.observations = f.observations;
}

// Whether the values spread over more than `relative` of the largest (a dense sweep of
// close values varies; repeats of one set-point within noise do not).
bool Varies(const std::vector<double>& v, double relative) {
  if (v.empty()) return false;
  const auto [low, high] = std::minmax_element(v.begin(), v.end());
  return *high - *low > relative * std::abs(*high);
}

double DiscardedFraction(const LawFit& fit, std::size_t rows) {
  return rows ? static_cast<double>(fit.discarded.size()) / static_cast<double>(rows) : 0.0;
}

constexpr const char* kNoDist =
    "no observation has P_dist (eq 5.9: the rotation load less a friction line, and no line was "
    "known: no states with the bit turning in air to fit one from)";

bool TooFew(LawFit& fit, std::size_t n, std::size_t parameters) {
  if (n >= parameters + 2) return false;
  fit.skipped = std::to_string(n) + " usable observations; a " + std::to_string(parameters) +
                "-parameter fit needs at least " + std::to_string(parameters + 2);
  return true;
}

// One observation's residual R - f(W, N; q) for Ceres.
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

double Aic(double rss, std::size_t n, std::size_t p) {
  return static_cast<double>(n) * std::log(rss / static_cast<double>(n)) +
         2.0 * static_cast<double>(p);
}

double R2(double rss, const std::vector<double>& y) {
  double mean = 0.0;
  for (const double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double total = 0.0;
  for (const double v : y) total += (v - mean) * (v - mean);
  return total > 0.0 ? 1.0 - rss / total : 0.0;
}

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

// The physical and data screens of a rate observation; the reason it is unusable, or empty.
// The physical screens come first, so that the feed test's N of 0.02 rev/min and R of zero
// or less is named as the bit not rotating rather than as a number out of range.
std::string RateScreen(const Observation& o, const FitSettings& s) {
  if (o.rpm < s.min_rpm) {
    return "bit not rotating: N " + Number(o.rpm) + " rev/min, below " + Number(s.min_rpm);
  }
  if (o.rate_ft_per_hr < s.min_rate_ft_per_hr) {
    return "not drilling: R " + Number(o.rate_ft_per_hr) + " ft/hr, below " +
           Number(s.min_rate_ft_per_hr);
  }
  if (!(o.w > 0.0) || !(o.rpm > 0.0) || !(o.rate_ft_per_hr > 0.0)) {
    return "not positive: W, N or R (the log fit of eq 5.3 needs all three)";
  }
  const double window_s = o.state.steady_to_s - o.state.steady_from_s;
  // A window of no length is one the table does not know (a user's table has no time).
  if (o.state.stepped != "depth" && std::isfinite(window_s) && window_s > 0.0 &&
      window_s * o.valid_fraction < s.min_valid_s) {
    return "short steady window: " + Number(window_s * o.valid_fraction) + " s valid, below " +
           Number(s.min_valid_s) + " s";
  }
  if (o.valid_fraction < s.min_valid_fraction) {
    return "dead channel span: only " + Percent(o.valid_fraction) + " of its window valid";
  }
  if (s.discard_buried_inserts && std::isfinite(o.rn_in_per_rev) &&
      o.rn_in_per_rev > s.longest_insert_in) {
    return "buried inserts: R/N " + Number(o.rn_in_per_rev) + " in/rev above the longest insert " +
           Number(s.longest_insert_in) + " in (buried inserts, section 5.4)";
  }
  return "";
}

// Bit balling (section 5.3): within one test, R fell although W or N rose, compared with
// the last state before it that the fit keeps (so that an outlier before a good state does
// not make the good one look balled). `candidates` in table order; returns the reasons by
// row.
std::map<std::size_t, std::string> BitBalling(const ObservationTable& t,
                                              const std::vector<std::size_t>& candidates,
                                              const std::map<std::size_t, std::string>& outliers,
                                              const FitSettings& s) {
  std::map<std::size_t, std::string> out;
  std::optional<std::size_t> last_kept;
  for (const std::size_t j : candidates) {
    if (last_kept) {
      const std::size_t i = *last_kept;
      const Observation& a = t.rows[i];
      const Observation& b = t.rows[j];
      const bool same_test =
          t.logs[i] == t.logs[j] && a.state.test == b.state.test && a.state.test != 0;
      const bool w_rose = b.w > a.w * (1.0 + s.balling_drop);
      const bool rose = w_rose || b.rpm > a.rpm * (1.0 + s.balling_drop);
      if (same_test && rose && b.rate_ft_per_hr < a.rate_ft_per_hr * (1.0 - s.balling_drop)) {
        out[j] = "bit balling: R fell " + Percent(1.0 - b.rate_ft_per_hr / a.rate_ft_per_hr) +
                 " from the state before as " + (w_rose ? "W" : "N") + " rose (section 5.3)";
        continue;
      }
    }
    if (!outliers.count(j)) last_kept = j;
  }
  return out;
}

RockFits FitRock(const ObservationTable& t,
                 const std::string& rock,
                 const std::vector<std::size_t>& rows,
                 const FitSettings& s) {
  RockFits out;
  out.rock = rock;
  out.rows = static_cast<int>(rows.size());

  // Penetration rate, eqs 5.2-5.5.
  LawFit& rate = out.rate;
  rate.form = "R = K W^x N^y";
  std::vector<std::size_t> usable;
  for (const std::size_t i : rows) {
    const std::string why = RateScreen(t.rows[i], s);
    if (why.empty()) {
      usable.push_back(i);
    } else {
      rate.discarded.push_back({i, why});
    }
  }
  std::vector<double> ws, ns;
  for (const std::size_t i : usable) ws.push_back(t.rows[i].w), ns.push_back(t.rows[i].rpm);
  const bool one_speed = !Varies(ns, 0.02);
  const std::size_t p = one_speed ? 2 : 3;
  if (!TooFew(rate, usable.size(), p)) {
    if (!Varies(ws, 0.02)) {
      rate.skipped = "every W is the same (" + Number(ws.front(), 4) + "): x cannot be fitted";
    }
  }
  if (rate.ok()) {
    Design d;
    d.rows = usable;
    d.x.resize(static_cast<Eigen::Index>(usable.size()), static_cast<Eigen::Index>(p));
    d.y.resize(static_cast<Eigen::Index>(usable.size()));
    for (std::size_t k = 0; k < usable.size(); ++k) {
      const Observation& o = t.rows[usable[k]];
      const auto r = static_cast<Eigen::Index>(k);
      d.x(r, 0) = 1.0;
      d.x(r, 1) = std::log(o.w);
      if (!one_speed) d.x(r, 2) = std::log(o.rpm);
      d.y(r) = std::log(o.rate_ft_per_hr);
    }
    // The Huber rule, then bit balling among what it kept and what it threw out: a balled
    // state is reported as such, not as a mere outlier.
    std::vector<Discarded> outliers;
    std::vector<int> keep = RobustKeep(d, s, outliers);
    std::map<std::size_t, std::string> outlier_reason;
    for (const Discarded& o : outliers) outlier_reason[o.row] = o.reason;
    const auto balled = BitBalling(t, usable, outlier_reason, s);
    for (const Discarded& o : outliers) {
      rate.discarded.push_back({o.row, balled.count(o.row) ? balled.at(o.row) : o.reason});
    }
    std::vector<int> kept_after;
    for (const int k : keep) {
      const std::size_t row = usable[static_cast<std::size_t>(k)];
      if (balled.count(row)) {
        rate.discarded.push_back({row, balled.at(row)});
      } else {
        kept_after.push_back(k);
      }
    }
    keep = kept_after;
    InfluenceScreen(d, s, keep, rate.discarded);
    std::sort(rate.discarded.begin(), rate.discarded.end(),
              [](const Discarded& a, const Discarded& b) { return a.row < b.row; });
    if (!TooFew(rate, keep.size(), p)) {
      FinishLinear(d, keep,
                   one_speed ? std::vector<std::string>{"ln_K", "x"}
                             : std::vector<std::string>{"ln_K", "x", "y"},
                   rate);
      if (one_speed) {
        rate.form = "R = K W^x (one speed)";
        rate.notes.push_back("y not determined: every N is " + Number(ns.front(), 4) +
                             " rev/min; K holds N^y at that speed");
      }
      // Back in R space: the law's own R^2 and AIC, and Duan's smearing factor (the log fit
      // estimates the median of R, E[R] = smearing x K W^x N^y).
      std::vector<double> w, n, r;
      double rss = 0.0, smear = 0.0;
      for (const int k : keep) {
        const Observation& o = t.rows[usable[static_cast<std::size_t>(k)]];
        w.push_back(o.w), n.push_back(o.rpm), r.push_back(o.rate_ft_per_hr);
        double predicted = rate.Value("ln_K") + rate.Value("x") * std::log(o.w);
        if (!one_speed) predicted += rate.Value("y") * std::log(o.rpm);
        rss += std::pow(o.rate_ft_per_hr - std::exp(predicted), 2);
        smear += std::exp(std::log(o.rate_ft_per_hr) - predicted);
      }
      rate.smearing = smear / static_cast<double>(keep.size());
      rate.r2_linear = R2(rss, r);
      rate.aic = Aic(rss, r.size(), p);

      // The same law and chapter 3's alternatives fitted in R space, compared by AIC.
      if (!one_speed) {
        out.rate_linear =
            RSpaceFit<PowerLaw, 3>("R = K W^x N^y (R space)", {"ln_K", "x", "y"},
                                   {rate.Value("ln_K"), rate.Value("x"), rate.Value("y")}, w, n, r);
        const LawFit& linear = out.rate_linear;
        LawFit maurer;  // eq 3.17: R = k W^2 N, linear in k
        maurer.form = "R = k W^2 N (Maurer, perfect cleaning)";
        double num = 0.0, den = 0.0;
        for (std::size_t i = 0; i < r.size(); ++i) {
          const double f = w[i] * w[i] * n[i];
          num += r[i] * f, den += f * f;
        }
        const double k = num / den;
        double rss_maurer = 0.0;
        for (std::size_t i = 0; i < r.size(); ++i)
          rss_maurer += std::pow(r[i] - k * w[i] * w[i] * n[i], 2);
        const double se_k = std::sqrt(rss_maurer / std::max<double>(1.0, r.size() - 1.0) / den);
        maurer.parameters =
            Estimates({"k"}, Eigen::VectorXd::Constant(1, k), Eigen::VectorXd::Constant(1, se_k),
                      static_cast<int>(r.size()) - 1);
        maurer.observations = static_cast<int>(r.size());
        maurer.r2 = maurer.r2_linear = R2(rss_maurer, r);
        maurer.aic = Aic(rss_maurer, r.size(), 1);
        out.alternatives.push_back(maurer);

        out.alternatives.push_back(
            RSpaceFit<Cunningham, 2>("R = c W^x N (Cunningham)", {"ln_c", "x"},
                                     {rate.Value("ln_K"), rate.Value("x")}, w, n, r));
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
            {std::log(std::max(start(0), 1e-12)), 1.0, std::log(std::max(start(1), 1e-12))}, w, n,
            r));

        double best = linear.ok() ? linear.aic : INFINITY;
        out.best_form = linear.ok() ? linear.form : "";
        for (const LawFit& a : out.alternatives) {
          if (a.ok() && a.aic < best) best = a.aic, out.best_form = a.form;
        }
      }
    }
  }
  int buried = 0;
  for (const std::size_t i : rows) {
    buried +=
        std::isfinite(t.rows[i].rn_in_per_rev) && t.rows[i].rn_in_per_rev > s.longest_insert_in;
  }
  if (buried > 0 && !s.discard_buried_inserts) {
    rate.notes.push_back(std::to_string(buried) +
                         " observations with R/N above the longest insert " +
                         Number(s.longest_insert_in) + " in (buried inserts, section 5.4), kept");
  }
  rate.discarded_fraction = DiscardedFraction(rate, rows.size());

  // Disturbance pressure P_dist = a W^b (table 5.4), by log fit with the same rule.
  LawFit& dist = out.disturbance;
  dist.form = "P_dist = a W^b";
  std::vector<std::size_t> with_dist;
  for (const std::size_t i : rows) {
    const Observation& o = t.rows[i];
    if (!(o.w > 0.0) || !(o.dist > 0.0)) {
      dist.discarded.push_back(
          {i, std::isnan(o.dist) ? std::string("not positive: P_dist unknown (no friction line, "
                                               "or a channel it needs unknown)")
              : !(o.w > 0.0)     ? "not positive: W " + Number(o.w)
                                 : "not positive: P_dist " + Number(o.dist) +
                                   " (the rotation load at or below the friction line)"});
    } else if (o.valid_fraction < s.min_valid_fraction) {
      dist.discarded.push_back(
          {i, "dead channel span: only " + Percent(o.valid_fraction) + " of its window valid"});
    } else if (o.rpm < s.min_rpm) {
      // Without rotation the rotation load is no cutting torque.
      dist.discarded.push_back(
          {i, "bit not rotating: N " + Number(o.rpm) + " rev/min, below " + Number(s.min_rpm)});
    } else {
      with_dist.push_back(i);
    }
  }
  std::vector<double> dist_w;
  for (const std::size_t i : with_dist) dist_w.push_back(t.rows[i].w);
  // Say why when no observation has P_dist at all: it is the rotation load less the
  // friction line, and there was none to subtract.
  const bool no_dist = std::none_of(rows.begin(), rows.end(),
                                    [&](std::size_t i) { return std::isfinite(t.rows[i].dist); });
  if (!TooFew(dist, with_dist.size(), 2) && !Varies(dist_w, 0.02)) {
    dist.skipped = "every W is the same: b cannot be fitted";
  } else if (no_dist && !rows.empty()) {
    dist.skipped = kNoDist;
  }
  if (dist.ok()) {
    Design d;
    d.rows = with_dist;
    d.x.resize(static_cast<Eigen::Index>(with_dist.size()), 2);
    d.y.resize(static_cast<Eigen::Index>(with_dist.size()));
    for (std::size_t k = 0; k < with_dist.size(); ++k) {
      const Observation& o = t.rows[with_dist[k]];
      const auto r = static_cast<Eigen::Index>(k);
      d.x(r, 0) = 1.0;
      d.x(r, 1) = std::log(o.w);
      d.y(r) = std::log(o.dist);
    }
    std::vector<int> keep = RobustKeep(d, s, dist.discarded);
    InfluenceScreen(d, s, keep, dist.discarded);
    if (!TooFew(dist, keep.size(), 2)) {
      FinishLinear(d, keep, {"ln_a", "b"}, dist);
      std::vector<double> y;
      double rss = 0.0, smear = 0.0;
      for (const int k : keep) {
        const Observation& o = t.rows[with_dist[static_cast<std::size_t>(k)]];
        const double predicted = dist.Value("ln_a") + dist.Value("b") * std::log(o.w);
        y.push_back(o.dist);
        rss += std::pow(o.dist - std::exp(predicted), 2);
        smear += std::exp(std::log(o.dist) - predicted);
      }
      dist.smearing = smear / static_cast<double>(keep.size());
      dist.r2_linear = R2(rss, y);
      dist.aic = Aic(rss, y.size(), 2);
    }
  }
  dist.discarded_fraction = DiscardedFraction(dist, rows.size());

  // Warren's torque model P_dist = K1 W + K2 sqrt(R/N) W (eqs 5.7-5.8), on the rows both
  // fits above kept.
  LawFit& warren = out.warren_torque;
  warren.form = "P_dist = [K1 + K2 sqrt(R/N)] W";
  std::vector<std::size_t> both;
  const auto dropped = [](const LawFit& f, std::size_t i) {
    return std::any_of(f.discarded.begin(), f.discarded.end(),
                       [&](const Discarded& d) { return d.row == i; });
  };
  for (const std::size_t i : rows) {
    if (!dropped(rate, i) && !dropped(dist, i) && std::isfinite(t.rows[i].rn_in_per_rev) &&
        t.rows[i].rn_in_per_rev >= 0.0) {
      both.push_back(i);
    }
  }
  if (TooFew(warren, both.size(), 2) && no_dist && !rows.empty()) warren.skipped = kNoDist;
  if (warren.ok()) {
    Eigen::MatrixXd x(static_cast<Eigen::Index>(both.size()), 2);
    Eigen::VectorXd y(static_cast<Eigen::Index>(both.size()));
    std::vector<double> ys;
    for (std::size_t k = 0; k < both.size(); ++k) {
      const Observation& o = t.rows[both[k]];
      const auto r = static_cast<Eigen::Index>(k);
      x(r, 0) = o.w;
      x(r, 1) = std::sqrt(o.rn_in_per_rev) * o.w;
      y(r) = o.dist;
      ys.push_back(o.dist);
    }
    const LinearFit f = FitLinear(x, y);
    if (!f.full_rank) {
      warren.skipped = "W and sqrt(R/N) W are proportional: K1 and K2 cannot be told apart";
    } else {
      warren.parameters = Estimates({"K1", "K2"}, f.coefficients, f.standard_errors, f.dof);
      warren.observations = f.observations;
      warren.r2 = warren.r2_linear = R2(f.residual_sum_of_squares, ys);
      warren.aic = Aic(f.residual_sum_of_squares, both.size(), 2);
    }
  }
  return out;
}

}  // namespace

double RateK(const LawFit& rate, bool smearing) {
  return std::exp(rate.Value("ln_K")) * (smearing ? rate.smearing : 1.0);
}

double LawFit::Value(const std::string& name) const {
  for (const Estimate& e : parameters) {
    if (e.name == name) return e.value;
  }
  throw std::logic_error("the fit " + form + " has no parameter " + name);
}

SteadyStateFits FitSteadyState(const ObservationTable& table, const FitSettings& settings) {
  SteadyStateFits out;
  std::map<std::string, std::vector<std::size_t>> by_rock;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    if (!table.rows[i].rock.empty()) by_rock[table.rows[i].rock].push_back(i);
  }
  for (const auto& [rock, rows] : by_rock)
    out.rocks.push_back(FitRock(table, rock, rows, settings));

  // The droop of eq 6.3 through the origin: N_setpoint - N = k P_rot, on states with the
  // bit loaded (W > 0) and the rotary set-point recorded.
  LawFit& droop = out.droop;
  droop.form = "N = N_no_load - k P_rot";
  double pp = 0.0, dp = 0.0;
  std::vector<double> d, load;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const Observation& o = table.rows[i];
    if (!std::isfinite(o.rpm_setpoint) || !std::isfinite(o.rpm) || !std::isfinite(o.rotation) ||
        !(o.w > 0.0) || o.rpm_setpoint <= 0.0 ||
        table.quantities.rotation != acquisition::Quantity::kRotationPressure) {
      continue;
    }
    d.push_back(o.rpm_setpoint - o.rpm);
    load.push_back(o.rotation);
    pp += o.rotation * o.rotation;
    dp += (o.rpm_setpoint - o.rpm) * o.rotation;
  }
  if (!TooFew(droop, d.size(), 1)) {
    const double k = dp / pp;
    double rss = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) rss += std::pow(d[i] - k * load[i], 2);
    const double se = std::sqrt(rss / static_cast<double>(d.size() - 1) / pp);
    droop.parameters = Estimates({"k"}, Eigen::VectorXd::Constant(1, k),
                                 Eigen::VectorXd::Constant(1, se), static_cast<int>(d.size()) - 1);
    droop.observations = static_cast<int>(d.size());
    droop.r2 = droop.r2_linear = R2(rss, d);
  }
  return out;
}

}  // namespace drillkit::regression

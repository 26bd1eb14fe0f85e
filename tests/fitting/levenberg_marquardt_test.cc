// The bounded Levenberg-Marquardt solver against closed forms: an exponential decay it must
// recover exactly from noiseless data, a straight line whose covariance is (X^T X)^-1, a box
// that holds the optimum at its bound, a Jacobian whose columns are dependent, and a
// large-residual decay that the Hessian solves in fewer passes than Gauss-Newton.
#include "fitting/levenberg_marquardt.h"

#include <gtest/gtest.h>

#include <cmath>

namespace drillkit::fitting {
namespace {

Eigen::VectorXd Times() {
  return Eigen::VectorXd::LinSpaced(50, 0.0, 4.9);
}

// y = a e^(-b t), q = (a, b).
void Decay(const Eigen::VectorXd& y,
           const Eigen::VectorXd& q,
           Eigen::VectorXd& r,
           Eigen::MatrixXd* jacobian) {
  const Eigen::ArrayXd e = (-q(1) * Times().array()).exp();
  r = y - (q(0) * e).matrix();
  if (jacobian == nullptr) return;
  jacobian->resize(y.size(), 2);
  jacobian->col(0) = -e.matrix();
  jacobian->col(1) = (q(0) * Times().array() * e).matrix();
}

const Eigen::VectorXd kFree = Eigen::VectorXd::Constant(2, INFINITY);

TEST(SolveLeastSquares, RecoversANoiselessDecayExactly) {
  const Eigen::VectorXd y = (3.0 * (-0.7 * Times().array()).exp()).matrix();
  const auto solution = SolveLeastSquares(
      [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* j) { Decay(y, q, r, j); },
      Eigen::Vector2d(1.0, 0.2), -kFree, kFree);
  ASSERT_TRUE(solution.usable);
  // From a start 3x off in a and b, to the digits double arithmetic carries.
  EXPECT_NEAR(solution.q(0), 3.0, 1e-10);
  EXPECT_NEAR(solution.q(1), 0.7, 1e-10);
  EXPECT_LT(solution.rss, 1e-20);
  EXPECT_TRUE(solution.full_rank);
  EXPECT_EQ(solution.residuals.size(), y.size());
}

TEST(SolveLeastSquares, CovarianceOfALineIsTheInverseGram) {
  // r = y - (q0 + q1 t): linear, so Gauss-Newton's step is the least-squares line, and
  // (J^T J)^-1 has the closed form of simple regression. The last steps are judged by the
  // cost (RSS 2.5e-3 here), which rounding blurs below 1e-16 of itself: a parameter error d
  // changes it by about n d^2 (n = 50), so d below 1e-10 cannot be seen, and that is the
  // tolerance on the line (QR's own is near 1e-15).
  Eigen::VectorXd y = 2.0 + 0.5 * Times().array();
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += 0.01 * std::sin(3.0 * static_cast<double>(i));
  Eigen::MatrixXd x(y.size(), 2);
  x.col(0).setOnes();
  x.col(1) = Times();
  const auto solution = SolveLeastSquares(
      [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* j) {
        r = y - x * q;
        if (j != nullptr) *j = -x;
      },
      Eigen::Vector2d::Zero(), -kFree, kFree);
  const Eigen::VectorXd exact = x.colPivHouseholderQr().solve(y);
  EXPECT_NEAR(solution.q(0), exact(0), 1e-10);
  EXPECT_NEAR(solution.q(1), exact(1), 1e-10);
  const double n = 50.0, mean_t = Times().mean();
  const double sxx = (Times().array() - mean_t).square().sum();
  EXPECT_NEAR(solution.unscaled_covariance(1, 1), 1.0 / sxx, 1e-12);
  EXPECT_NEAR(solution.unscaled_covariance(0, 0), 1.0 / n + mean_t * mean_t / sxx, 1e-12);
  EXPECT_NEAR(solution.unscaled_covariance(0, 1), -mean_t / sxx, 1e-12);
  // Simple regression's standard error of the slope, s / sqrt(Sxx), s^2 = RSS / (n - 2); the
  // RSS at the solver's line is the least-squares RSS to well within 1e-9 of itself.
  const double s2 = (y - x * exact).squaredNorm() / (n - 2.0);
  EXPECT_NEAR(StandardErrors(solution, y.size())(1), std::sqrt(s2 / sxx),
              1e-9 * std::sqrt(s2 / sxx));
}

TEST(SolveLeastSquares, TheBoxHoldsTheOptimumAtItsBound) {
  const Eigen::VectorXd y = (3.0 * (-0.7 * Times().array()).exp()).matrix();
  const auto solution = SolveLeastSquares(
      [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* j) { Decay(y, q, r, j); },
      Eigen::Vector2d(1.0, 0.2), Eigen::Vector2d(-INFINITY, 0.0), Eigen::Vector2d(INFINITY, 0.5));
  EXPECT_DOUBLE_EQ(solution.q(1), 0.5);  // b = 0.7 lies outside [0, 0.5]
  // a is then the best for b = 0.5: sum y e / sum e^2.
  const Eigen::ArrayXd e = (-0.5 * Times().array()).exp();
  EXPECT_NEAR(solution.q(0), (y.array() * e).sum() / e.square().sum(), 1e-9);
}

TEST(SolveLeastSquares, DependentColumnsGiveNaNCovariance) {
  // y = (q0 + q1) t: only the sum is determined.
  const Eigen::VectorXd y = 1.5 * Times();
  const auto solution = SolveLeastSquares(
      [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* j) {
        r = y - (q(0) + q(1)) * Times();
        if (j != nullptr) {
          j->resize(y.size(), 2);
          j->col(0) = j->col(1) = -Times();
        }
      },
      Eigen::Vector2d::Zero(), -kFree, kFree);
  EXPECT_NEAR(solution.q(0) + solution.q(1), 1.5, 1e-12);
  EXPECT_FALSE(solution.full_rank);
  EXPECT_TRUE(std::isnan(solution.unscaled_covariance(0, 0)));
  // Neither parameter is known: NaN, not a standard error of 0.
  const Eigen::VectorXd se = StandardErrors(solution, y.size());
  EXPECT_TRUE(std::isnan(se(0)) && std::isnan(se(1)));
}

// y = 2 e^(-0.7 t) + 0.6 cos 1.3t: a decay fitted where the residuals stay large and
// smooth, so that Gauss-Newton converges only linearly (13 passes here against 6). The optimum's
// truth is the profile over b (for each b, a = sum y e / sum e^2 in closed form) minimised by
// golden section to 1e-13. Given the Hessian, J^T J + sum r d2r/dq2 (d2r/da db = t e^(-bt), d2r/db2
// = -a t^2 e^(-bt)), the solver, at the rate forms' tolerances, reaches the same optimum (to 1e-9)
// in fewer passes over the residuals than Gauss-Newton alone; both to the profile's b within 1e-8.
TEST(MinimizeSumOfSquares, TheHessianReachesTheOptimumInFewerPasses) {
  const Eigen::ArrayXd t = Times().array();
  const Eigen::ArrayXd y = 2.0 * (-0.7 * t).exp() + 0.6 * (1.3 * t).cos();
  int passes = 0;
  const auto normal = [&](bool with_hessian) {
    return [&, with_hessian](const Eigen::VectorXd& q, NormalEquationsAt* at) {
      ++passes;
      const Eigen::ArrayXd e = (-q(1) * t).exp();
      const Eigen::ArrayXd r = y - q(0) * e;
      if (at != nullptr) {
        Eigen::MatrixXd j(t.size(), 2);
        j.col(0) = -e.matrix();
        j.col(1) = (q(0) * t * e).matrix();
        at->gram = j.transpose() * j;
        at->gradient = j.transpose() * r.matrix();
        at->hessian.resize(0, 0);
        if (with_hessian) {
          at->hessian = at->gram;
          at->hessian(0, 1) += (r * t * e).sum();
          at->hessian(1, 0) = at->hessian(0, 1);
          at->hessian(1, 1) -= (r * q(0) * t * t * e).sum();
        }
      }
      return r.square().sum();
    };
  };
  const auto profile = [&](double b) {
    const Eigen::ArrayXd e = (-b * t).exp();
    const double a = (y * e).sum() / e.square().sum();
    return (y - a * e).square().sum();
  };
  double low = 0.1, high = 2.0;
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
  while (high - low > 1e-13) {
    const double m1 = high - golden * (high - low), m2 = low + golden * (high - low);
    (profile(m1) < profile(m2) ? high : low) = profile(m1) < profile(m2) ? m2 : m1;
  }
  const double b_truth = 0.5 * (low + high);
  const Eigen::Vector2d start(1.0, 0.2);
  LeastSquaresOptions tight;  // as the rate forms run it
  tight.function_tolerance = tight.parameter_tolerance = 1e-14;
  tight.gradient_tolerance = 1e-16;
  passes = 0;
  const LeastSquaresSolution newton =
      MinimizeSumOfSquares(normal(true), start, -kFree, kFree, tight);
  const int newton_passes = passes;
  passes = 0;
  const LeastSquaresSolution gauss =
      MinimizeSumOfSquares(normal(false), start, -kFree, kFree, tight);
  const int gauss_passes = passes;
  ASSERT_TRUE(newton.usable && gauss.usable);
  EXPECT_NEAR(newton.q(1), b_truth, 1e-8);
  EXPECT_NEAR(gauss.q(1), b_truth, 1e-8);
  EXPECT_NEAR(newton.q(0), gauss.q(0), 1e-9 * std::abs(gauss.q(0)));
  EXPECT_LT(newton_passes, gauss_passes);
}

}  // namespace
}  // namespace drillkit::fitting

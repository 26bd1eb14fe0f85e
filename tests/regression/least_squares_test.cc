// Least squares against the closed forms of simple regression.
#include "regression/least_squares.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fitting/estimate.h"

namespace drillkit::regression {
namespace {

// y = a + b x + e: b = Sxy / Sxx, a = ybar - b xbar, se(b) = s / sqrt(Sxx),
// se(a) = s sqrt(1/n + xbar^2 / Sxx), s^2 = RSS / (n - 2).
TEST(FitLinear, SimpleRegressionClosedForm) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> y = {2.1, 3.9, 6.2, 7.8, 10.1, 12.2, 13.8};
  const double n = 7;
  double xbar = 0, ybar = 0;
  for (std::size_t i = 0; i < x.size(); ++i) xbar += x[i] / n, ybar += y[i] / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - xbar) * (x[i] - xbar);
    sxy += (x[i] - xbar) * (y[i] - ybar);
    syy += (y[i] - ybar) * (y[i] - ybar);
  }
  const double b = sxy / sxx, a = ybar - b * xbar;
  const double rss = syy - b * sxy;
  const double s = std::sqrt(rss / (n - 2));
  Eigen::MatrixXd design(7, 2);
  Eigen::VectorXd target(7);
  for (int i = 0; i < 7; ++i)
    design(i, 0) = 1.0, design(i, 1) = x[static_cast<std::size_t>(i)],
              target(i) = y[static_cast<std::size_t>(i)];
  const LinearFit fit = FitLinear(design, target);
  ASSERT_TRUE(fit.full_rank);
  EXPECT_NEAR(fit.coefficients(0), a, 1e-12);
  EXPECT_NEAR(fit.coefficients(1), b, 1e-12);
  EXPECT_NEAR(fit.standard_errors(1), s / std::sqrt(sxx), 1e-12);
  EXPECT_NEAR(fit.standard_errors(0), s * std::sqrt(1.0 / n + xbar * xbar / sxx), 1e-12);
  EXPECT_NEAR(fit.r2, 1.0 - rss / syy, 1e-12);
  EXPECT_EQ(fit.dof, 5);
}

TEST(FitLinear, DependentColumnsAreReported) {
  Eigen::MatrixXd design(4, 2);
  design << 1, 2, 2, 4, 3, 6, 4, 8;
  const LinearFit fit = FitLinear(design, Eigen::Vector4d(1, 2, 3, 4));
  EXPECT_FALSE(fit.full_rank);
  EXPECT_TRUE(std::isnan(fit.standard_errors(0)));
}

// A tall design takes Cholesky QR's passes (64 rows and more): simple regression's closed
// form again, from long double sums, on 5000 rows whose x sits 1000 from its spread's width
// (the design's condition number near 2e3, so that each digit it costs shows): the
// coefficients to 1e-10 of themselves, the standard errors and R^2 to 1e-10.
TEST(FitLinear, TallDesignsMatchSimpleRegressionsClosedForm) {
  const int n = 5000;
  Eigen::MatrixXd design(n, 2);
  Eigen::VectorXd target(n);
  long double xbar = 0, ybar = 0;
  for (int i = 0; i < n; ++i) {
    const double x = 1000.0 + std::sin(0.37 * i);
    design(i, 0) = 1.0, design(i, 1) = x;
    target(i) = 3.0 - 0.002 * x + 0.01 * std::cos(1.3 * i);
    xbar += x, ybar += target(i);
  }
  xbar /= n, ybar /= n;
  long double sxx = 0, sxy = 0, syy = 0;
  for (int i = 0; i < n; ++i) {
    const long double dx = design(i, 1) - xbar, dy = target(i) - ybar;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
  }
  const long double b = sxy / sxx, a = ybar - b * xbar, rss = syy - b * sxy;
  const long double s = std::sqrt(rss / (n - 2));
  const LinearFit fit = FitLinear(design, target);
  ASSERT_TRUE(fit.full_rank);
  EXPECT_NEAR(fit.coefficients(0), static_cast<double>(a),
              1e-10 * std::abs(static_cast<double>(a)));
  EXPECT_NEAR(fit.coefficients(1), static_cast<double>(b),
              1e-10 * std::abs(static_cast<double>(b)));
  const double se_b = static_cast<double>(s / std::sqrt(sxx));
  const double se_a = static_cast<double>(s * std::sqrt(1.0L / n + xbar * xbar / sxx));
  EXPECT_NEAR(fit.standard_errors(1), se_b, 1e-10 * se_b);
  EXPECT_NEAR(fit.standard_errors(0), se_a, 1e-10 * se_a);
  EXPECT_NEAR(fit.residual_sum_of_squares, static_cast<double>(rss),
              1e-10 * static_cast<double>(rss));
  EXPECT_NEAR(fit.r2, static_cast<double>(1.0L - rss / syy), 1e-10);
  EXPECT_EQ(fit.dof, n - 2);
}

// Near dependence is the pivoting QR's to judge: a tall design whose third column is the
// second plus 1e-9 of noise, and one whose third is the second exactly, fit as
// ColPivHouseholderQR fits them (rank and all), not by the Cholesky passes.
TEST(FitLinear, TallNearlyDependentDesignsTakeThePivotingQr) {
  const int n = 400;
  Eigen::MatrixXd design(n, 3);
  Eigen::VectorXd target(n);
  for (int i = 0; i < n; ++i) {
    design(i, 0) = 1.0;
    design(i, 1) = std::sin(0.1 * i);
    design(i, 2) = design(i, 1) + 1e-9 * std::cos(2.9 * i);
    target(i) = 1.0 + design(i, 1) + 0.1 * std::sin(7.0 * i);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  const LinearFit near = FitLinear(design, target);
  EXPECT_EQ(near.full_rank, qr.rank() == 3);
  EXPECT_LE((near.coefficients - qr.solve(target)).norm(), 1e-12 * qr.solve(target).norm());
  design.col(2) = design.col(1);
  const LinearFit exact = FitLinear(design, target);
  EXPECT_FALSE(exact.full_rank);
  EXPECT_TRUE(std::isnan(exact.standard_errors(2)));
}

// Table values, and the expansion beyond the table (t(0.975, 60) = 2.0003, t(.., 120) =
// 1.9799, the normal's 1.9600 in the limit).
// The interval is value +- t se on the residual degrees of freedom; a value held (se 0) is
// its own interval.
TEST(MakeEstimate, IntervalFromTheStudentQuantile) {
  const fitting::Estimate e = fitting::MakeEstimate("x", 0.5, 0.1, 10);
  EXPECT_DOUBLE_EQ(e.low95, 0.5 - 2.2281 * 0.1);
  EXPECT_DOUBLE_EQ(e.high95, 0.5 + 2.2281 * 0.1);
  const fitting::Estimate held = fitting::MakeEstimate("delay_s", 0.2, 0.0, 0);
  EXPECT_EQ(held.low95, 0.2);
  EXPECT_EQ(held.high95, 0.2);
}

TEST(StudentT95, TableAndExpansion) {
  EXPECT_DOUBLE_EQ(fitting::StudentT95(1), 12.7062);
  EXPECT_DOUBLE_EQ(fitting::StudentT95(10), 2.2281);
  EXPECT_DOUBLE_EQ(fitting::StudentT95(30), 2.0423);
  EXPECT_NEAR(fitting::StudentT95(60), 2.0003, 2e-4);
  EXPECT_NEAR(fitting::StudentT95(120), 1.9799, 2e-4);
  EXPECT_NEAR(fitting::StudentT95(1000000), 1.96, 1e-4);
  EXPECT_TRUE(std::isnan(fitting::StudentT95(0)));
}

}  // namespace
}  // namespace drillkit::regression

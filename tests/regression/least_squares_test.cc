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

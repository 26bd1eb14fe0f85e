#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "regression/rock_fits.h"

// What the steady-state fits share: the estimates' shape, the law-space statistics and the
// words their messages use. Internal to regression/.
namespace drillkit::regression {

// Estimates with their 95 % intervals (t quantile on dof).
std::vector<Estimate> Estimates(const std::vector<std::string>& names,
                                const Eigen::VectorXd& value,
                                const Eigen::VectorXd& se,
                                int dof);

// n ln(RSS / n) + 2 p.
double Aic(double rss, std::size_t n, std::size_t p);
// The median of v (not empty): the middle value, or the mean of the middle two; exactly those
// order statistics, found without ordering every value.
double Median(const std::vector<double>& v);
// sum (y - mean y)^2, in SumOf's running sums.
double SumOfSquaresAboutMean(const std::vector<double>& y);
// 1 - RSS / TSS of y (0 when y does not vary).
double R2(double rss, const std::vector<double>& y);

// Whether the values spread over more than `relative` of the largest (a dense sweep of
// close values varies; repeats of one set-point within noise do not).
bool Varies(const std::vector<double>& v, double relative);

// True, with `fit.skipped` saying so, when n observations are too few for the parameters
// (fewer than parameters + 2: a residual scale needs some left over).
bool TooFew(LawFit& fit, std::size_t n, std::size_t parameters);

double DiscardedFraction(const LawFit& fit, std::size_t rows);

std::string Percent(double fraction);          // "37 %"
std::string Number(double v, int digits = 3);  // as messages print numbers

}  // namespace drillkit::regression

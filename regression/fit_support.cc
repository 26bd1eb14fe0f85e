#include "regression/fit_support.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/sums.h"

namespace drillkit::regression {

std::vector<Estimate> Estimates(const std::vector<std::string>& names,
                                const Eigen::VectorXd& value,
                                const Eigen::VectorXd& se,
                                int dof) {
  std::vector<Estimate> out;
  const double t = fitting::StudentT95(dof);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    out.push_back({names[i], value(k), se(k), value(k) - t * se(k), value(k) + t * se(k)});
  }
  return out;
}

double Aic(double rss, std::size_t n, std::size_t p) {
  return static_cast<double>(n) * std::log(rss / static_cast<double>(n)) +
         2.0 * static_cast<double>(p);
}

double SumOfSquaresAboutMean(const std::vector<double>& y) {
  const double mean = SumOf(y) / static_cast<double>(y.size());
  return SumOf(y, [mean](double v) { return (v - mean) * (v - mean); });
}

double R2(double rss, const std::vector<double>& y) {
  const double total = SumOfSquaresAboutMean(y);
  return total > 0.0 ? 1.0 - rss / total : 0.0;
}

bool Varies(const std::vector<double>& v, double relative) {
  if (v.empty()) return false;
  const auto [low, high] = std::minmax_element(v.begin(), v.end());
  return *high - *low > relative * std::abs(*high);
}

bool TooFew(LawFit& fit, std::size_t n, std::size_t parameters) {
  if (n >= parameters + 2) return false;
  fit.skipped = std::to_string(n) + " usable observations; a " + std::to_string(parameters) +
                "-parameter fit needs at least " + std::to_string(parameters + 2);
  return true;
}

double DiscardedFraction(const LawFit& fit, std::size_t rows) {
  return rows ? static_cast<double>(fit.discarded.size()) / static_cast<double>(rows) : 0.0;
}

std::string Percent(double fraction) {
  std::ostringstream text;
  text.precision(0);
  text << std::fixed << 100.0 * fraction << " %";
  return text.str();
}

std::string Number(double v, int digits) {
  std::ostringstream text;
  text.precision(digits);
  text << v;
  return text.str();
}

}  // namespace drillkit::regression

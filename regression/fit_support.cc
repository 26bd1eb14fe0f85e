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

namespace {

// The k-th smallest of v (0-based) and the next (k + 1 held at the last), by ordering a
// copy.
std::pair<double, double> OrderedPair(std::vector<double> v, std::size_t k) {
  const std::size_t next = std::min(k + 1, v.size() - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  const double at_k = v[k];
  if (next == k) return {at_k, at_k};
  return {at_k, *std::min_element(v.begin() + static_cast<long>(k) + 1, v.end())};
}

// The same by Floyd and Rivest's sampling: the ranks of a strided sample of about 4 sqrt(n)
// values bracket k between two of them, 5 standard deviations of k's rank in the sample on
// either side; one pass counts the values below the bracket and keeps those in it (without a
// branch on the data: a value in the bracket is a coin's toss), and those few are ordered.
// Exact whenever the bracket holds both ranks (the count says so); the whole is ordered when
// it does not.
std::pair<double, double> OrderStatistics(const std::vector<double>& v, std::size_t k) {
  const std::size_t n = v.size();
  if (n < 4096) return OrderedPair(v, k);
  const std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(n) / 4));
  std::vector<double> sample;
  sample.reserve(n / stride + 1);
  for (std::size_t i = 0; i < n; i += stride) sample.push_back(v[i]);
  std::sort(sample.begin(), sample.end());
  const std::size_t m = sample.size(), at = k / stride;
  // The rank of k's value in the sample has a standard deviation of at most sqrt(m) / 2.
  const auto margin = static_cast<std::size_t>(2.5 * std::sqrt(static_cast<double>(m))) + 2;
  const double low = sample[at > margin ? at - margin : 0];
  const double high = sample[std::min(at + margin, m - 1)];
  // Room for twice the values the bracket holds on average, grown should they be more (a
  // strided sample of a periodic series can be far from a random one).
  std::vector<double> within(std::min(n, 4 * (margin + 1) * stride));
  std::size_t below = 0, kept = 0;
  for (const double x : v) {
    below += x < low;
    within[kept] = x;
    kept += x >= low && x <= high;
    if (kept == within.size()) within.resize(std::min(n, 2 * kept));
  }
  within.resize(kept);
  const std::size_t next = std::min(k + 1, n - 1);
  if (!(below <= k && next < below + kept)) return OrderedPair(v, k);
  return OrderedPair(std::move(within), k - below);
}

}  // namespace

double Median(const std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  if (v.size() % 2 == 1) return OrderStatistics(v, mid).first;
  const auto [lower, upper] = OrderStatistics(v, mid - 1);
  return 0.5 * (upper + lower);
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

// The median the Huber rule scales by, against the order statistics of a full sort.
#include "regression/fit_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace drillkit::regression {
namespace {

double SortedMedian(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t mid = v.size() / 2;
  return v.size() % 2 == 1 ? v[mid] : 0.5 * (v[mid] + v[mid - 1]);
}

// To the bit: smooth spreads (the bracket of the sample holds the middle), ties by the
// thousand (many values equal to the bracket's ends), values all alike, a sorted and a
// reversed run (the strided sample sees their order), two clusters with the middle in the
// gap between them, and lengths from 1 to 100001 (below and above the sampling's threshold).
TEST(Median, IsTheMiddleOrderStatisticsExactly) {
  std::mt19937_64 random(13);
  std::normal_distribution<double> normal(0.0, 0.05);
  std::uniform_int_distribution<int> small(0, 9);
  std::vector<std::vector<double>> cases;
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{100},
                              std::size_t{4097}, std::size_t{100000}, std::size_t{100001}}) {
    std::vector<double> smooth(n), ties(n), sorted(n);
    for (std::size_t i = 0; i < n; ++i) {
      smooth[i] = normal(random), ties[i] = small(random), sorted[i] = static_cast<double>(i);
    }
    cases.push_back(smooth);
    cases.push_back(ties);
    cases.push_back(sorted);
    std::reverse(sorted.begin(), sorted.end());
    cases.push_back(sorted);
  }
  cases.push_back(std::vector<double>(10000, 0.25));
  std::vector<double> clusters;
  for (int i = 0; i < 5000; ++i) clusters.push_back(-1.0 - 1e-3 * i), clusters.push_back(1.0 + i);
  cases.push_back(clusters);
  for (const std::vector<double>& v : cases) {
    EXPECT_EQ(Median(v), SortedMedian(v)) << v.size() << " values";
  }
}

}  // namespace
}  // namespace drillkit::regression

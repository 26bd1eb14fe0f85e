#include "core/sums.h"

#include <gtest/gtest.h>

#include <vector>

namespace drillkit {
namespace {

// 1 + 2 + ... + n = n (n + 1) / 2 and 1 + 4 + ... + n^2 = n (n + 1) (2n + 1) / 6, exactly
// (whole numbers far below 2^53), for every length of the four running sums' tail.
TEST(SumOf, SumsEveryValueOnceForEveryLength) {
  for (std::size_t n = 0; n <= 41; ++n) {
    std::vector<double> values;
    for (std::size_t k = 1; k <= n; ++k) values.push_back(static_cast<double>(k));
    const double whole = static_cast<double>(n);
    EXPECT_EQ(SumOf(values), whole * (whole + 1.0) / 2.0) << n;
    EXPECT_EQ(SumOf(values, [](double x) { return x * x; }),
              whole * (whole + 1.0) * (2.0 * whole + 1.0) / 6.0)
        << n;
  }
}

}  // namespace
}  // namespace drillkit

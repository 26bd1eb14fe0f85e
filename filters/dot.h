#pragma once

#include <cstddef>

namespace drillkit::filters {

// Sum of a[k] b[k] with four partial sums, so that the additions do not wait on one
// another (a single running sum is bound by the adder's latency, four to one multiply-add
// apart; the compiler may not reorder floating-point sums by itself). The rounding differs
// from the left-to-right sum by a few units in the last place.
inline double Dot(const double* a, const double* b, std::size_t n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  const std::size_t whole = n - n % 4;
  std::size_t k = 0;
  for (; k < whole; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  for (; k < n; ++k) s0 += a[k] * b[k];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace drillkit::filters

#pragma once

#include <cstddef>
#include <span>

namespace drillkit {

// The sum of term(x) over `values`, in four running sums: one running total waits on each
// addition in turn, four let them overlap (as NumPy's pairwise sum does not wait on one
// total either). The order of the additions is fixed, so the sum is the same on every run.
template <typename Term>
double SumOf(std::span<const double> values, Term term) {
  double partial[4] = {};
  std::size_t k = 0;
  for (; k + 4 <= values.size(); k += 4) {
    for (std::size_t j = 0; j < 4; ++j) partial[j] += term(values[k + j]);
  }
  for (; k < values.size(); ++k) partial[0] += term(values[k]);
  return (partial[0] + partial[1]) + (partial[2] + partial[3]);
}

inline double SumOf(std::span<const double> values) {
  return SumOf(values, [](double x) { return x; });
}

}  // namespace drillkit

#pragma once

#include <cstddef>

#include "core/simd.h"

namespace drillkit::regression {

// A tall design's columns and the values fitted, each `rows` long.
inline constexpr std::size_t kMaxGramColumns = 4;
struct TallColumns {
  const double* x[kMaxGramColumns] = {};
  std::size_t columns = 0;  // 1 to kMaxGramColumns
  const double* y = nullptr;
  std::size_t rows = 0;
};

// The passes of a Cholesky QR over a tall design, compiled once for each SimdTarget (rows in
// vector lanes; the targets differ by rounding only):
//   gram: with U = X T (T upper triangular, p x p column-major; null for the identity),
//         U^T U into gram (p x p column-major), U^T y into moment and the sum of y into *y_sum;
//   residuals: sum (y - X c)^2 into *rss and sum (y - mean)^2 into *total;
//   influence: each row's hat value h_i = x_i^T G x_i (G the inverse Gram matrix, p x p
//         column-major) and Cook's distance D_i = e_i^2 h_i / (p s2 (1 - h_i)^2),
//         e_i = y_i - x_i c: the largest D_i (the first row of it; -1 and row 0 when none is
//         a number), its row and h_i, and the largest h_i.
struct Influence {
  std::size_t worst = 0;
  double worst_d = -1.0, worst_h = 0.0, max_h = 0.0;
};
struct GramKernels {
  SimdTarget target;
  void (*gram)(const TallColumns& d, const double* t, double* gram, double* moment, double* y_sum);
  void (*residuals)(const TallColumns& d, const double* c, double mean, double* rss, double* total);
  Influence (*influence)(const TallColumns& d, const double* c, const double* g, double s2);
};

// The kernels compiled for `target`; throws drillkit::Error when this CPU lacks it.
const GramKernels& GramKernelsFor(SimdTarget target);
// Those of ActiveSimdTarget().
const GramKernels& ActiveGramKernels();

}  // namespace drillkit::regression

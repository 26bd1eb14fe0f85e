#pragma once

#include <cstddef>

#include "core/simd.h"

namespace drillkit::regression {

// The observations of an R-space rate fit as columns, alike indexed: R and what the laws take
// of W and N (1/N and 1/W^2 only Warren's form reads: null for the others).
struct RateColumns {
  const double* r = nullptr;
  const double* ln_w = nullptr;
  const double* ln_n = nullptr;
  const double* inverse_n = nullptr;
  const double* inverse_w2 = nullptr;
  std::size_t size = 0;
};

// Chapter 3's forms that are fitted in R space, and their parameters q:
//   kPowerLaw   R = e^q0 W^q1 N^q2 (eq 5.2)
//   kCunningham R = e^q0 W^q1 N (eq 3.19, 1 / 0.424 sigma_d as e^q0)
//   kWarren     R = (e^q0 / (N^q1 W^2) + e^q2 / N)^-1 (eq 3.21, S and D absorbed)
enum class RateLaw { kPowerLaw, kCunningham, kWarren };
constexpr int ParameterCount(RateLaw law) {
  return law == RateLaw::kCunningham ? 2 : 3;
}

// Where a pass puts its sums beside the cost (each null when not wanted; gram and gradient
// given whenever hessian is): J^T J (p x p, column-major), J^T r (p), and the Hessian of
// half the cost J^T J + sum r d2r/dq2 (p x p), with J = dr/dq.
struct RateLawPass {
  double* gram = nullptr;
  double* gradient = nullptr;
  double* hessian = nullptr;
};

// One pass over the observations at q: returns the sum of squared residuals r = R - f(q),
// and the sums `out` asks for, from the law's closed-form derivatives. Compiled once for each
// SimdTarget: the targets sum in different lane counts, so they differ by rounding only.
using RateLawSums = double (*)(const RateColumns& columns, const double* q, const RateLawPass& out);

struct RateLawKernels {
  SimdTarget target;
  RateLawSums power_law, cunningham, warren;
  RateLawSums For(RateLaw law) const;
};

// The kernels compiled for `target`; throws drillkit::Error when this CPU lacks it.
const RateLawKernels& RateLawKernelsFor(SimdTarget target);
// Those of ActiveSimdTarget().
const RateLawKernels& ActiveRateLawKernels();

}  // namespace drillkit::regression

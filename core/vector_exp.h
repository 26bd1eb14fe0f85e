#pragma once

#include <span>

#include "core/simd.h"

namespace drillkit {

// e^x of every element in place, in the vector lanes of the active target (core/simd.h):
// within 2 ulp of libm's exp (1 ulp at worst in its test, tests/core/vector_exp_test.cc).
// Each vector whose elements are all in [-708, 709] is reduced to e^r 2^n with
// n = round(x / ln 2) and |r| <= ln 2 / 2 (Cody and Waite's two-part ln 2), e^r by its Taylor
// series to r^13 (the remainder below 5e-18 of it) and 2^n built in the exponent bits; a
// vector with any other element (the results that overflow, are subnormal, or NaN) takes
// libm's exp element by element, so those are libm's to the bit.
void ExpInPlace(std::span<double> values);
// The same on a target the caller names (a test, a bench); throws drillkit::Error when this
// CPU does not run it.
void ExpInPlace(std::span<double> values, SimdTarget target);

// ln x of every element in place, in the same lanes: within 2 ulp of libm's log (its test,
// tests/core/vector_exp_test.cc). Each normal positive number is taken apart as 2^e m with m
// in [sqrt(1/2), sqrt(2)), ln m = 2 atanh((m - 1) / (m + 1)) by its odd series and e ln 2 in
// two parts; any other element (zero, negative, subnormal, infinite or NaN) takes libm's log.
// So an element's log depends on its value alone (on a given target), not on its
// neighbours or its place: the logs of a column's parts are those of the whole column.
void LogInPlace(std::span<double> values);
void LogInPlace(std::span<double> values, SimdTarget target);

}  // namespace drillkit

#pragma once

#include <cmath>
#include <cstddef>

#include "core/vector_lanes.h"

namespace drillkit {

namespace exp_lanes {
constexpr double kLog2e = 1.4426950408889634074;
// ln 2 in two parts: the first with its last 11 bits zero, so n kLn2Hi is exact for |n| < 2^11.
constexpr double kLn2Hi = 6.93145751953125e-1;
constexpr double kLn2Lo = 1.42860682030941723212e-6;
// 1.5 2^52: adding it rounds to a whole number (round to nearest) and leaves that number in
// the low bits of the sum.
constexpr double kRoundingShift = 6755399441055744.0;
constexpr long long kRoundingShiftBits = 0x4338000000000000;
constexpr double kLowest = -708.0;
constexpr double kHighest = 709.0;

constexpr double InverseFactorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;
  return 1.0 / f;
}
}  // namespace exp_lanes

// v = e^v in every lane whose v is in [-708, 709], by core/vector_exp.h's method, without
// looking at the lanes one by one: a lane outside (or NaN) is marked -1 in `outside` and its
// result is not e^v, for the caller to redo (ExpInLanes).
template <std::size_t L>
[[gnu::always_inline]] inline void ExpInsideInLanes(Vector<L>& v, Mask<L>& outside) {
  using namespace exp_lanes;
  using Lanes = Vector<L>;
  using Mask = drillkit::Mask<L>;
  outside |= ~((v >= kLowest) & (v <= kHighest));
  v = v < kLowest ? kLowest : v;
  v = v > kHighest ? kHighest : v;
  const Lanes shifted = v * kLog2e + kRoundingShift;
  const Lanes whole = shifted - kRoundingShift;  // n = round(x / ln 2)
  const Lanes r = (v - whole * kLn2Hi) - whole * kLn2Lo;
  Lanes e = Lanes{} + InverseFactorial(13);
  e = e * r + InverseFactorial(12);
  e = e * r + InverseFactorial(11);
  e = e * r + InverseFactorial(10);
  e = e * r + InverseFactorial(9);
  e = e * r + InverseFactorial(8);
  e = e * r + InverseFactorial(7);
  e = e * r + InverseFactorial(6);
  e = e * r + InverseFactorial(5);
  e = e * r + InverseFactorial(4);
  e = e * r + InverseFactorial(3);
  e = e * r + 0.5;
  e = e * r + 1.0;
  e = e * r + 1.0;
  // 2^n: n + 1023 in the exponent bits (n is in [-1021, 1023] for x in [-708, 709]).
  const Mask exponent = (reinterpret_cast<Mask>(shifted) - kRoundingShiftBits + 1023) << 52;
  v = e * reinterpret_cast<Lanes>(exponent);
}

// Whether any lane of a mask is set; whether every lane is.
template <std::size_t L>
[[gnu::always_inline]] inline bool AnyLane(const Mask<L>& m) {
  long long any = 0;
  for (std::size_t i = 0; i < L; ++i) any |= m[i];
  return any != 0;
}
template <std::size_t L>
[[gnu::always_inline]] inline bool AllLanes(const Mask<L>& m) {
  long long every = -1;
  for (std::size_t i = 0; i < L; ++i) every &= m[i];
  return every != 0;
}

// v = e^v in every lane: a vector with any lane outside [-708, 709] takes libm's exp lane by
// lane, so those are libm's to the bit.
template <std::size_t L>
[[gnu::always_inline]] inline void ExpInLanes(Vector<L>& v) {
  const Vector<L> x = v;
  Mask<L> outside{};
  ExpInsideInLanes<L>(v, outside);
  if (AnyLane<L>(outside)) {
    for (std::size_t i = 0; i < L; ++i) v[i] = std::exp(x[i]);
  }
}

}  // namespace drillkit

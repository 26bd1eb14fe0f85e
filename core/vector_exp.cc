#include "core/vector_exp.h"

#include <cmath>
#include <cstddef>
#include <cstring>

#include "core/vector_lanes.h"

namespace drillkit {
namespace {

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

template <std::size_t L>
[[gnu::always_inline]] inline void ExpLanes(double* x, std::size_t n) {
  using Lanes = Vector<L>;
  using Mask = drillkit::Mask<L>;
  std::size_t k = 0;
  for (; k + L <= n; k += L) {
    Lanes v;
    Load<L>(v, x + k);
    const Mask inside = (v >= kLowest) & (v <= kHighest);
    long long every = -1;
    for (std::size_t i = 0; i < L; ++i) every &= inside[i];
    if (every == 0) {
      for (std::size_t i = 0; i < L; ++i) x[k + i] = std::exp(x[k + i]);
      continue;
    }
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
    const Lanes result = e * reinterpret_cast<Lanes>(exponent);
    std::memcpy(x + k, &result, sizeof result);
  }
  for (; k < n; ++k) x[k] = std::exp(x[k]);
}

void ExpBaseline(double* x, std::size_t n) {
  ExpLanes<2>(x, n);
}
#if defined(__x86_64__)
[[gnu::target("avx2,fma")]] void ExpAvx2(double* x, std::size_t n) {
  ExpLanes<4>(x, n);
}
[[gnu::target("avx512f")]] void ExpAvx512(double* x, std::size_t n) {
  ExpLanes<8>(x, n);
}
#endif

using ExpKernel = void (*)(double*, std::size_t);

ExpKernel KernelFor(SimdTarget target) {
  RequireSimdTarget(target);
  switch (target) {
#if defined(__x86_64__)
    case SimdTarget::kAvx2:
      return ExpAvx2;
    case SimdTarget::kAvx512:
      return ExpAvx512;
#endif
    default:
      return ExpBaseline;
  }
}

}  // namespace

void ExpInPlace(std::span<double> values) {
  static const ExpKernel kernel = KernelFor(ActiveSimdTarget());
  kernel(values.data(), values.size());
}

void ExpInPlace(std::span<double> values, SimdTarget target) {
  KernelFor(target)(values.data(), values.size());
}

}  // namespace drillkit

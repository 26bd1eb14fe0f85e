#include "core/vector_exp.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "core/exp_lanes.h"

namespace drillkit {
namespace {

template <std::size_t L>
[[gnu::always_inline]] inline void ExpLanes(double* x, std::size_t n) {
  std::size_t k = 0;
  for (; k + L <= n; k += L) {
    Vector<L> v;
    Load<L>(v, x + k);
    ExpInLanes<L>(v);
    std::memcpy(x + k, &v, sizeof v);
  }
  for (; k < n; ++k) x[k] = std::exp(x[k]);
}

// ln 2 in two parts (exp_lanes.h), and the constants that take a double apart.
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr long long kMantissaBits = 0x000FFFFFFFFFFFFF;
constexpr long long kOneBits = 0x3FF0000000000000;
constexpr long long kTwoTo52Bits = 0x4330000000000000;  // 2^52: its low bits hold a whole number
constexpr double kTwoTo52 = 4503599627370496.0;

// ln v in every lane where v is a normal positive number (the others' lanes hold no
// meaning).
template <std::size_t L>
[[gnu::always_inline]] inline void LogOfNormal(const Vector<L>& v, Vector<L>& result) {
  using Lanes = Vector<L>;
  using Mask = drillkit::Mask<L>;
  // x = 2^e m, m in [1, 2), then in [sqrt(1/2), sqrt(2)).
  const Mask bits = reinterpret_cast<Mask>(v);
  Lanes m = reinterpret_cast<Lanes>((bits & kMantissaBits) | kOneBits);
  Lanes e = reinterpret_cast<Lanes>((bits >> 52) | kTwoTo52Bits) - (kTwoTo52 + 1023.0);
  const Mask big = m > kSqrt2;
  m = big ? m * 0.5 : m;
  e = big ? e + 1.0 : e;
  // ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.1716: 2 s (1 + z / 3 + z^2 / 5 + ...)
  // with z = s^2 <= 0.0295, to z^10 / 21 (the rest below 1e-18 of it).
  const Lanes f = m - 1.0;
  const Lanes s = f / (m + 1.0);
  const Lanes z = s * s;
  Lanes p = Lanes{} + 1.0 / 21.0;
  for (int odd = 19; odd >= 3; odd -= 2) p = p * z + 1.0 / odd;
  const Lanes twice_s = s + s;
  const Lanes ln_m = twice_s + twice_s * z * p;
  result = e * exp_lanes::kLn2Hi + (ln_m + e * exp_lanes::kLn2Lo);
}

// The logs of `count` <= L values at x, those of the values that are not normal positive
// numbers libm's; the last vector is filled out with ones, so that every value's log is the
// same wherever it lies.
template <std::size_t L>
[[gnu::always_inline]] inline void LogVector(double* x, std::size_t count) {
  using Lanes = Vector<L>;
  using Mask = drillkit::Mask<L>;
  Lanes v = Lanes{} + 1.0;
  std::memcpy(&v, x, count * sizeof(double));
  const Mask inside =
      (v >= std::numeric_limits<double>::min()) & (v <= std::numeric_limits<double>::max());
  Lanes result;
  LogOfNormal<L>(v, result);
  std::memcpy(x, &result, count * sizeof(double));
  if (AllLanes<L>(inside)) return;
  for (std::size_t i = 0; i < count; ++i) {
    if (inside[i] == 0) x[i] = std::log(v[i]);
  }
}

template <std::size_t L>
[[gnu::always_inline]] inline void LogLanes(double* x, std::size_t n) {
  std::size_t k = 0;
  for (; k + L <= n; k += L) LogVector<L>(x + k, L);
  if (k < n) LogVector<L>(x + k, n - k);
}

void ExpBaseline(double* x, std::size_t n) {
  ExpLanes<2>(x, n);
}
void LogBaseline(double* x, std::size_t n) {
  LogLanes<2>(x, n);
}
#if defined(__x86_64__)
[[gnu::target("avx2,fma")]] void ExpAvx2(double* x, std::size_t n) {
  ExpLanes<4>(x, n);
}
[[gnu::target("avx2,fma")]] void LogAvx2(double* x, std::size_t n) {
  LogLanes<4>(x, n);
}
[[gnu::target("avx512f")]] void ExpAvx512(double* x, std::size_t n) {
  ExpLanes<8>(x, n);
}
[[gnu::target("avx512f")]] void LogAvx512(double* x, std::size_t n) {
  LogLanes<8>(x, n);
}
#endif

struct Kernels {
  void (*exp)(double*, std::size_t);
  void (*log)(double*, std::size_t);
};

#if defined(__x86_64__)
constexpr Kernels kAvx2{ExpAvx2, LogAvx2};
constexpr Kernels kAvx512{ExpAvx512, LogAvx512};
#endif
constexpr Kernels kBaseline{ExpBaseline, LogBaseline};

const Kernels& KernelsFor(SimdTarget target) {
  return SelectKernels(target, kBaseline, DRILLKIT_X86(&kAvx2), DRILLKIT_X86(&kAvx512));
}

const Kernels& ActiveKernels() {
  static const Kernels& kernels = KernelsFor(ActiveSimdTarget());
  return kernels;
}

}  // namespace

void ExpInPlace(std::span<double> values) {
  ActiveKernels().exp(values.data(), values.size());
}

void ExpInPlace(std::span<double> values, SimdTarget target) {
  KernelsFor(target).exp(values.data(), values.size());
}

void LogInPlace(std::span<double> values) {
  ActiveKernels().log(values.data(), values.size());
}

void LogInPlace(std::span<double> values, SimdTarget target) {
  KernelsFor(target).log(values.data(), values.size());
}

}  // namespace drillkit

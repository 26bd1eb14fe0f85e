#pragma once

#include <string_view>
#include <vector>

namespace drillkit {

// The instruction sets drillkit's vector kernels are compiled for. One binary holds them
// all; the widest the CPU has is chosen at run time (or the one DRILLKIT_SIMD names).
enum class SimdTarget {
  kBaseline,  // x86-64's SSE2 (or the build's own target off x86-64): 2 doubles a vector
  kAvx2,      // AVX2 with FMA: 4 doubles, fused multiply-add
  kAvx512,    // AVX-512F: 8 doubles, fused multiply-add
};

std::string_view SimdTargetName(SimdTarget target);

// The targets this CPU runs, narrowest first; kBaseline always.
std::vector<SimdTarget> SupportedSimdTargets();

// The target the kernels use: the environment's DRILLKIT_SIMD (baseline, avx2 or avx512)
// when it is set, or else the widest supported. Decided once. Throws drillkit::InputError
// when DRILLKIT_SIMD names a target that is unknown or that this CPU lacks.
SimdTarget ActiveSimdTarget();

// Throws drillkit::Error when this CPU does not run `target`: a kernel chosen by a caller (a
// bench, a test) must be one the machine can execute.
void RequireSimdTarget(SimdTarget target);

// Of a set of kernels compiled once per target, the one for `target` (after
// RequireSimdTarget): the AVX2 and AVX-512 sets are DRILLKIT_X86(&set), null off x86-64.
template <typename Kernels>
const Kernels& SelectKernels(SimdTarget target,
                             const Kernels& baseline,
                             const Kernels* avx2,
                             const Kernels* avx512) {
  RequireSimdTarget(target);
  if (target == SimdTarget::kAvx2 && avx2 != nullptr) return *avx2;
  if (target == SimdTarget::kAvx512 && avx512 != nullptr) return *avx512;
  return baseline;
}

#if defined(__x86_64__)
#define DRILLKIT_X86(x) (x)
#else
#define DRILLKIT_X86(x) nullptr
#endif

}  // namespace drillkit

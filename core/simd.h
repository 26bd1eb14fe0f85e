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

}  // namespace drillkit

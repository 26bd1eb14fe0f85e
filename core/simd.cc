#include "core/simd.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include "core/error.h"

namespace drillkit {
namespace {

constexpr SimdTarget kTargets[] = {SimdTarget::kBaseline, SimdTarget::kAvx2, SimdTarget::kAvx512};

bool Supported(SimdTarget target) {
  switch (target) {
    case SimdTarget::kBaseline:
      return true;
#if defined(__x86_64__)
    case SimdTarget::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SimdTarget::kAvx512:
      return __builtin_cpu_supports("avx512f");
#else
    default:
      return false;
#endif
  }
  return false;
}

SimdTarget Choose() {
  const std::vector<SimdTarget> supported = SupportedSimdTargets();
  const char* requested = std::getenv("DRILLKIT_SIMD");
  if (requested == nullptr || *requested == '\0') return supported.back();
  std::string names;
  for (const SimdTarget target : supported) {
    if (SimdTargetName(target) == requested) return target;
    names += (names.empty() ? "" : ", ") + std::string(SimdTargetName(target));
  }
  throw InputError("DRILLKIT_SIMD", requested, "expected a vector target this CPU runs: " + names);
}

}  // namespace

std::string_view SimdTargetName(SimdTarget target) {
  switch (target) {
    case SimdTarget::kBaseline:
      return "baseline";
    case SimdTarget::kAvx2:
      return "avx2";
    case SimdTarget::kAvx512:
      return "avx512";
  }
  return "baseline";
}

std::vector<SimdTarget> SupportedSimdTargets() {
  std::vector<SimdTarget> out;
  std::copy_if(std::begin(kTargets), std::end(kTargets), std::back_inserter(out), Supported);
  return out;
}

void RequireSimdTarget(SimdTarget target) {
  if (!Supported(target))
    throw Error("this CPU does not run the " + std::string(SimdTargetName(target)) + " kernels");
}

SimdTarget ActiveSimdTarget() {
  static const SimdTarget target = Choose();
  return target;
}

}  // namespace drillkit

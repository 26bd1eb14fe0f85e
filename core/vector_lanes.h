#pragma once

#include <cstddef>
#include <cstring>

namespace drillkit {

// L doubles in one vector (GCC's and Clang's vector extension). The compiler lowers it to
// the instructions of the function it is inlined into, so one body, inlined into functions
// compiled for each SimdTarget (core/simd.h), serves every target.
template <std::size_t L>
struct VectorOf {
  typedef double type __attribute__((vector_size(L * sizeof(double))));
};
template <std::size_t L>
using Vector = typename VectorOf<L>::type;

// The result of comparing two Vector<L>: -1 in a lane where it holds, 0 where not.
template <std::size_t L>
struct MaskOf {
  typedef long long type __attribute__((vector_size(L * sizeof(long long))));
};
template <std::size_t L>
using Mask = typename MaskOf<L>::type;

template <std::size_t L>
[[gnu::always_inline]] inline void Load(Vector<L>& v, const double* from) {
  std::memcpy(&v, from, sizeof v);
}

}  // namespace drillkit

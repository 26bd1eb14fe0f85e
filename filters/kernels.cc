#include "filters/kernels.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/vector_lanes.h"

namespace drillkit::filters {
namespace {

// Lanes over outputs: L consecutive outputs share each tap, two groups of them at a time and
// the taps in two partial sums, so that four multiply-adds are in flight.
template <std::size_t L>
[[gnu::always_inline]] inline void CorrelateLanes(const double* taps,
                                                  std::size_t tap_count,
                                                  const double* line,
                                                  std::size_t outputs,
                                                  double* out) {
  std::size_t i = 0;
  for (; i + 2 * L <= outputs; i += 2 * L) {
    Vector<L> a_even{}, a_odd{}, b_even{}, b_odd{}, x;
    std::size_t k = 0;
    for (; k + 1 < tap_count; k += 2) {
      Load<L>(x, line + i + k);
      a_even += taps[k] * x;
      Load<L>(x, line + i + L + k);
      b_even += taps[k] * x;
      Load<L>(x, line + i + k + 1);
      a_odd += taps[k + 1] * x;
      Load<L>(x, line + i + L + k + 1);
      b_odd += taps[k + 1] * x;
    }
    if (k < tap_count) {
      Load<L>(x, line + i + k);
      a_even += taps[k] * x;
      Load<L>(x, line + i + L + k);
      b_even += taps[k] * x;
    }
    a_even += a_odd;
    b_even += b_odd;
    std::memcpy(out + i, &a_even, sizeof a_even);
    std::memcpy(out + i + L, &b_even, sizeof b_even);
  }
  for (; i < outputs; ++i) {
    double even = 0.0, odd = 0.0;
    std::size_t k = 0;
    for (; k + 1 < tap_count; k += 2) {
      even += taps[k] * line[i + k];
      odd += taps[k + 1] * line[i + k + 1];
    }
    if (k < tap_count) even += taps[k] * line[i + k];
    out[i] = even + odd;
  }
}

// The block's inputs' share of every row in [first, first + W): the sum of the input
// columns' rows, weighted by the inputs, in two partial sums (even and odd inputs).
template <std::size_t W>
[[gnu::always_inline]] inline void InputShare(
    Vector<W>& sum, const double* column, std::size_t stride, const double* x, std::size_t m) {
  Vector<W> even{}, odd{}, w;
  std::size_t j = 0;
  for (; j + 1 < m; j += 2, column += 2 * stride) {
    Load<W>(w, column);
    even += w * x[j];
    Load<W>(w, column + stride);
    odd += w * x[j + 1];
  }
  if (j < m) {
    Load<W>(w, column);
    even += w * x[j];
  }
  sum = even + odd;
}

// Lanes over the rows of the block form, for N states (the thesis's 2 and 4) where the output
// and the states fit one vector of W lanes: the rows stay in a register from block to block,
// so that the one sequential part, the states' share, waits on no memory.
template <std::size_t W, std::size_t N>
[[gnu::always_inline]] inline void AdvanceInRegister(
    const BlockForm& form, const double* x, std::size_t blocks, double* state, double* out) {
  static_assert(N + 1 <= W);
  const std::size_t m = form.inputs, stride = form.stride;
  Vector<W> rows{}, state_columns[N];
  for (std::size_t c = 0; c < N; ++c) {
    rows[c + 1] = state[c];
    Load<W>(state_columns[c], form.columns + (m + c) * stride);
  }
  for (std::size_t b = 0; b < blocks; ++b, x += m) {
    Vector<W> next;
    InputShare<W>(next, form.columns, stride, x, m);
    for (std::size_t c = 0; c < N; ++c) next += state_columns[c] * rows[c + 1];
    rows = next;
    out[b] = rows[0];
  }
  for (std::size_t c = 0; c < N; ++c) state[c] = rows[c + 1];
}

// Any number of states: L rows at a time, the states read from memory.
template <std::size_t L>
[[gnu::always_inline]] inline void AdvanceThroughMemory(const BlockForm& form,
                                                        const double* x,
                                                        std::size_t blocks,
                                                        double* state,
                                                        double* scratch,
                                                        double* out) {
  const std::size_t m = form.inputs, n = form.states, stride = form.stride;
  const std::size_t rows = n + 1;
  for (std::size_t b = 0; b < blocks; ++b, x += m) {
    for (std::size_t r = 0; r < rows; r += L) {
      Vector<L> sum, w;
      InputShare<L>(sum, form.columns + r, stride, x, m);
      const double* column = form.columns + m * stride + r;
      for (std::size_t c = 0; c < n; ++c, column += stride) {
        Load<L>(w, column);
        sum += w * state[c];
      }
      std::memcpy(scratch + r, &sum, sizeof sum);
    }
    out[b] = scratch[0];
    std::copy(scratch + 1, scratch + rows, state);
  }
}

// The thesis's cascades in a register, any other through memory. Two states take 4 lanes on
// every target (the baseline makes them of two 2-lane registers; 8 would only add idle
// lanes), four states the 8 of AVX-512.
template <std::size_t L>
[[gnu::always_inline]] inline void AdvanceLanes(const BlockForm& form,
                                                const double* x,
                                                std::size_t blocks,
                                                double* state,
                                                double* scratch,
                                                double* out) {
  if (form.states == 2) return AdvanceInRegister<4, 2>(form, x, blocks, state, out);
  if constexpr (L >= 8) {
    if (form.states == 4) return AdvanceInRegister<L, 4>(form, x, blocks, state, out);
  }
  AdvanceThroughMemory<L>(form, x, blocks, state, scratch, out);
}

void CorrelateBaseline(const double* t, std::size_t m, const double* l, std::size_t n, double* o) {
  CorrelateLanes<2>(t, m, l, n, o);
}
void AdvanceBaseline(
    const BlockForm& f, const double* x, std::size_t b, double* s, double* w, double* o) {
  AdvanceLanes<2>(f, x, b, s, w, o);
}

#if defined(__x86_64__)
[[gnu::target("avx2,fma")]] void CorrelateAvx2(
    const double* t, std::size_t m, const double* l, std::size_t n, double* o) {
  CorrelateLanes<4>(t, m, l, n, o);
}
[[gnu::target("avx2,fma")]] void AdvanceAvx2(
    const BlockForm& f, const double* x, std::size_t b, double* s, double* w, double* o) {
  AdvanceLanes<4>(f, x, b, s, w, o);
}
[[gnu::target("avx512f")]] void CorrelateAvx512(
    const double* t, std::size_t m, const double* l, std::size_t n, double* o) {
  CorrelateLanes<8>(t, m, l, n, o);
}
[[gnu::target("avx512f")]] void AdvanceAvx512(
    const BlockForm& f, const double* x, std::size_t b, double* s, double* w, double* o) {
  AdvanceLanes<8>(f, x, b, s, w, o);
}
#endif

constexpr FilterKernels kBaseline{SimdTarget::kBaseline, CorrelateBaseline, AdvanceBaseline};
#if defined(__x86_64__)
constexpr FilterKernels kAvx2{SimdTarget::kAvx2, CorrelateAvx2, AdvanceAvx2};
constexpr FilterKernels kAvx512{SimdTarget::kAvx512, CorrelateAvx512, AdvanceAvx512};
#endif

}  // namespace

const FilterKernels& KernelsFor(SimdTarget target) {
  return SelectKernels(target, kBaseline, DRILLKIT_X86(&kAvx2), DRILLKIT_X86(&kAvx512));
}

const FilterKernels& ActiveKernels() {
  static const FilterKernels& kernels = KernelsFor(ActiveSimdTarget());
  return kernels;
}

}  // namespace drillkit::filters

#pragma once

#include <cstddef>

#include "core/simd.h"

namespace drillkit::filters {

// A cascade in block state-space form (Decimator): each block of `inputs` samples gives one
// output and the next `states` states, as one matrix-vector product over the block's inputs
// and the states before it. `columns` holds that matrix column by column, `stride` rows to
// a column (rows past states + 1 are zero; stride is a multiple of 8): column j < inputs is
// input j's weights, column inputs + c state c's; row 0 is the output, row 1 + r state r.
struct BlockForm {
  std::size_t inputs = 0;
  std::size_t states = 0;
  std::size_t stride = 0;
  const double* columns = nullptr;
};

// The filters' inner loops, compiled once for each SimdTarget. Every target computes the
// same sums in the same order of terms within a lane, so targets differ only by rounding:
// a fused multiply-add rounds once where the baseline rounds twice.
struct FilterKernels {
  SimdTarget target;
  // out[i] = sum_k taps[k] line[i + k] for i < outputs; line holds outputs + taps - 1
  // values (a FIR filter with its taps reversed).
  void (*correlate)(const double* taps,
                    std::size_t tap_count,
                    const double* line,
                    std::size_t outputs,
                    double* out);
  // `blocks` blocks of form.inputs samples from x through `form`: the outputs to out, the
  // states carried in `state` (form.states values). `scratch` holds form.stride values.
  void (*advance_blocks)(const BlockForm& form,
                         const double* x,
                         std::size_t blocks,
                         double* state,
                         double* scratch,
                         double* out);
};

// The kernels compiled for `target`; throws drillkit::Error when this CPU lacks it.
const FilterKernels& KernelsFor(SimdTarget target);
// Those of ActiveSimdTarget().
const FilterKernels& ActiveKernels();

}  // namespace drillkit::filters

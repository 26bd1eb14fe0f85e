#pragma once

#include <span>
#include <vector>

#include "filters/iir.h"
#include "filters/kernels.h"
#include "filters/resampler.h"

namespace drillkit::filters {

// Decimation by an integer factor behind an anti-alias low-pass: every sample goes through
// the filter, every factor-th filtered sample comes out (the first at input sample
// factor - 1, so output k is the filtered input at k factor + factor - 1). Streaming: blocks
// of any size in, the outputs they complete out; the filter state carries over.
//
// The cascade runs in block state-space form: with s the DF2T states of every section,
// s[t+1] = A s[t] + B x[t] and y[t] = C s[t] + D x[t], a block of M = factor inputs gives
// s[t+M] = A^M s[t] + sum_j A^(M-1-j) B x[t+j] and the one output wanted as a dot product
// likewise. That is the same filter (outputs agree with SosFilter's to rounding, about
// 1e-15 relative) with no sample-to-sample dependency chain: the inputs' share of a block is
// n + 1 independent dot products, and only the n-state recurrence from block to block is
// sequential, so it runs about twice as fast as filtering every sample and keeping one in M.
// The products run in the vector kernels of filters/kernels.h, rows in lanes.
class Decimator final : public Resampler {
 public:
  // Throws drillkit::Error for a factor below 1, or when the anti-alias filter's -3 dB
  // point lies at or above the new Nyquist frequency (fs / (2 factor)).
  // The block products run in `kernels` (the active target's unless a test or bench chooses).
  Decimator(int factor,
            SosCoefficients anti_alias,
            double sample_rate_hz,
            const FilterKernels& kernels = ActiveKernels());

  void Reset();
  // Starts the filter in its steady state for `level`.
  void SetSteadyState(double level) override;
  // Appends the decimated outputs of `in` to `out`.
  void ProcessBlock(std::span<const double> in, std::vector<double>& out) override;
  // Nothing is held back: an output comes with the last input of its block.
  void Flush(std::vector<double>&) override {}

  int factor() const { return factor_; }

 private:
  // `blocks` consecutive blocks of factor inputs from x: their outputs appended to out,
  // the state carried past them.
  void Advance(const double* x, std::size_t blocks, std::vector<double>& out);

  int factor_;
  std::size_t states_;          // n = 2 x sections
  std::vector<double> step_a_;  // A, n x n row-major, and B, n: the single step
  std::vector<double> step_b_;
  // The block form's columns (BlockForm): input j's weights, row 0 the output's
  // (C A^(M-2-j) B for j < M-1, D for j = M-1) and row 1 + r state r's (row r of
  // A^(M-1-j) B); then state c's, row 0 C A^(M-1) and row 1 + r A^M.
  std::vector<double> columns_;
  std::size_t stride_ = 0;  // BlockForm::stride
  const FilterKernels* kernels_;
  std::vector<double> state_;
  std::vector<double> scratch_;
  std::vector<double> pending_;  // inputs since the last output, fewer than factor
};

}  // namespace drillkit::filters

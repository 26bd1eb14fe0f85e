#pragma once

#include <span>
#include <vector>

#include "filters/iir.h"

namespace drillkit::filters {

// Decimation by an integer factor behind an anti-alias low-pass: every sample goes through
// the filter, every factor-th filtered sample comes out (the first at input sample
// factor - 1, so output k is the filtered input at k factor + factor - 1). Streaming: blocks
// of any size in, the outputs they complete out; the filter state carries over.
class Decimator {
 public:
  // Throws drillkit::Error for a factor below 1, or when the anti-alias filter's -3 dB
  // point lies at or above the new Nyquist frequency (fs / (2 factor)).
  Decimator(int factor, SosCoefficients anti_alias, double sample_rate_hz);

  void Reset();
  // Starts the filter in its steady state for `level`.
  void SetSteadyState(double level);
  // Appends the decimated outputs of `in` to `out`.
  void ProcessBlock(std::span<const double> in, std::vector<double>& out);

  int factor() const { return factor_; }

 private:
  int factor_;
  SosFilter filter_;
  int phase_ = 0;
};

}  // namespace drillkit::filters

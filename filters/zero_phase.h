#pragma once

#include <span>
#include <vector>

#include "filters/fir.h"
#include "filters/iir.h"

namespace drillkit::filters {

// How forward-backward filtering treats the ends of a record: an odd extension of padlen
// samples at each end (2 x[0] - x[padlen..1], and likewise at the end), and the filter
// started in its steady state for the first padded sample, in both passes.
enum class EdgePolicy {
  kScipy,   // padlen = 3 max(len(a), len(b)) (SciPy's filtfilt; sosfiltfilt's equivalent)
  kMatlab,  // padlen = 3 x filter order (Matlab's filtfilt)
  kNone,    // no extension; the passes start from rest
};

// The padding each policy uses for a design: for a SOS cascade, len(a) = len(b) = 2 x
// sections + 1 less the trailing zeros of first-order sections (as SciPy counts).
std::size_t PadLength(const SosCoefficients& sos, EdgePolicy policy);
std::size_t PadLength(std::span<const double> fir_taps, EdgePolicy policy);

// Zero-phase filtering: forward, then backward over the reversed result, so the phase
// cancels and the magnitude is squared. Throws drillkit::Error
// when the record is not longer than the padding (SciPy's rule), naming both lengths.
std::vector<double> FiltFilt(const SosCoefficients& sos,
                             std::span<const double> x,
                             EdgePolicy policy = EdgePolicy::kScipy);
std::vector<double> FiltFilt(std::span<const double> fir_taps,
                             std::span<const double> x,
                             EdgePolicy policy = EdgePolicy::kScipy);

// Linear-phase FIR filtering with its group delay removed (the thesis's "phase error
// corrected", section 5.1): y[n] is the causal output at n + (taps - 1) / 2, the filter
// started in its steady state for x[0] and the record continued at its last value for the
// delay. Needs an odd number of taps (a whole-sample delay).
std::vector<double> FilterDelayCompensated(std::span<const double> fir_taps,
                                           std::span<const double> x);

// FilterDelayCompensated as the record comes, for one too long to hold: input n gives output
// n - delay, and Finish the last `delay` outputs, each the value the whole record gives.
class DelayCompensatedFir {
 public:
  // Throws drillkit::Error for an even number of taps.
  explicit DelayCompensatedFir(std::span<const double> fir_taps);
  std::size_t delay() const { return delay_; }
  // Appends the output `delay` inputs before x to `out`, once there is one.
  void Push(double x, std::vector<double>& out);
  // Appends the outputs still owed, once, at the record's end: continued at its last value.
  void Finish(std::vector<double>& out);

 private:
  FirFilter filter_;
  std::size_t delay_;
  std::size_t pushed_ = 0;
  double last_ = 0.0;
};

}  // namespace drillkit::filters

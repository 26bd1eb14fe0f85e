#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "filters/iir.h"

namespace drillkit::filters {

// A streaming rate change behind an anti-alias low-pass: blocks of any size in, the outputs
// they complete out, the filter state carried over. Output m is the filtered input at input
// position t_m = (m + 1) r - 1, r = input rate / output rate (for a whole r, input sample
// m r + r - 1, as Decimator gives it).
class Resampler {
 public:
  virtual ~Resampler() = default;
  // Starts the filter in its steady state for `level`, as if it had been input forever.
  virtual void SetSteadyState(double level) = 0;
  // Appends the outputs that `in` completes to `out`.
  virtual void ProcessBlock(std::span<const double> in, std::vector<double>& out) = 0;
  // Appends the outputs still held back (those at positions the input has reached, whose
  // interpolation wanted inputs after the last), the input held at its last value.
  virtual void Flush(std::vector<double>& out) = 0;
};

// Resampling by a ratio r that is not whole (25 Hz to 10 Hz: 2.5). Every input goes through
// the anti-alias IIR; every D-th filtered input is kept (D = 1 below r = 4, else the whole part
// of r / 2, so that 2 to 4 kept samples fall to an output), and output m is the kept stream
// interpolated at t_m by a Kaiser-windowed sinc (beta 8, about 80 dB of stop band) cut off at
// 0.45 of the output rate (0.9 of its Nyquist), over 50 kept samples an output so that its
// transition band is a tenth of the output rate wide (1 Hz at 10 Hz: flat to 4 Hz). The
// kernel is tabulated at 1/512 of a sample and read linearly between; each output's weights
// are scaled to sum to 1, so a constant passes exactly. The interpolation is centred on t_m
// (no delay of its own), so outputs lag behind the input; Flush gives the last ones. t_m is
// computed from m, never accumulated, so an hour at any ratio does not drift.
class InterpolatingResampler final : public Resampler {
 public:
  // Throws drillkit::Error for a ratio not above 1, or when the anti-alias filter's -3 dB
  // point lies at or above the output's Nyquist frequency.
  InterpolatingResampler(double ratio, SosCoefficients anti_alias, double sample_rate_hz);

  void SetSteadyState(double level) override;
  void ProcessBlock(std::span<const double> in, std::vector<double>& out) override;
  void Flush(std::vector<double>& out) override;

 private:
  // Appends every output whose taps have arrived (all that the input has reached when
  // `flushing`).
  void Emit(std::vector<double>& out, bool flushing);
  double Kept(std::int64_t j) const;  // kept sample j, held beyond either end
  double Kernel(double u) const;      // the tabulated h(u)

  double ratio_;  // inputs an output
  int stride_;    // D
  double step_;   // kept samples an output, r / D
  int half_taps_;
  SosFilter filter_;
  std::vector<double> kernel_;  // h(k / 512) for k = 0 .. half_taps 512 (h is even)
  std::vector<double> kept_;    // kept samples from index first_ on
  std::int64_t first_ = 0;
  std::int64_t received_ = 0;  // inputs so far
  std::int64_t next_ = 0;      // the next output's m
  double level_ = 0.0;         // the filtered input before the first
};

// The resampler by `ratio` inputs an output from `input_rate_hz`: a Decimator where the
// ratio is whole (to 1e-6: a text log's rate is known to its times' rounding), an
// InterpolatingResampler otherwise. Throws drillkit::Error for a ratio below 1.
std::unique_ptr<Resampler> MakeResampler(double ratio,
                                         double input_rate_hz,
                                         SosCoefficients anti_alias);

// Whether MakeResampler takes `ratio` as whole (within 1e-6 of it, relative).
bool IsWholeRatio(double ratio);

}  // namespace drillkit::filters

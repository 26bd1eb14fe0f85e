#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "filters/real_fft.h"

namespace drillkit::filters {

enum class ConvolutionMethod { kAuto, kDirect, kFft };

// The cheaper way to run `taps` taps over `samples` samples, by counting floating-point
// operations: direct form 2 x taps per output; overlap-save with an N-point real FFT pair,
// about 5 N log2 N + 4 N per block of N - taps + 1 outputs (FFTW's real transforms cost
// about half of the complex 5 N log2 N each). Short filters and short records stay direct.
ConvolutionMethod ChooseConvolutionMethod(std::size_t taps, std::size_t samples);

// The FFT length overlap-save uses for `taps` taps: the power of two that minimises the
// operation count per output above, at least 2 x taps.
std::size_t OverlapSaveFftSize(std::size_t taps);

// Causal FIR filtering by overlap-save with FFTW3 real transforms: the same output as
// FirFilter (y[n] = sum_k h[k] x[n - k]) to rounding, for any block sizes, with no latency
// (a partial block is transformed as it is, zero-padded).
class FftConvolver {
 public:
  // fft_size 0: OverlapSaveFftSize(taps). Otherwise a power of two above taps.
  explicit FftConvolver(std::vector<double> taps, std::size_t fft_size = 0);
  ~FftConvolver();
  FftConvolver(FftConvolver&&) noexcept;
  FftConvolver& operator=(FftConvolver&&) noexcept;

  void Reset();
  // History as if the input had been `level` forever.
  void SetSteadyState(double level);
  void ProcessBlock(std::span<const double> in, std::span<double> out);
  std::size_t fft_size() const;

 private:
  std::unique_ptr<RealFft> fft_;
  std::vector<std::complex<double>> taps_spectrum_;  // scaled by 1 / n for the inverse
  std::size_t taps_ = 0;
  std::vector<double> history_;  // the last taps - 1 inputs, oldest first
};

// One-shot causal convolution, x taken as zero before its start (scipy.signal.lfilter(h, 1,
// x)); kAuto picks by ChooseConvolutionMethod. Both methods agree to about 1e-15 relative to
// the output's scale (tests/filters/fft_convolution_test.cc holds them to 1e-9).
std::vector<double> Convolve(std::span<const double> taps,
                             std::span<const double> x,
                             ConvolutionMethod method = ConvolutionMethod::kAuto);

}  // namespace drillkit::filters

#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "filters/kernels.h"

namespace drillkit::filters {

// Windows for FIR design, symmetric over N taps (n = 0 .. N-1).
enum class Window {
  kRectangular,
  kHamming,   // 0.54 - 0.46 cos(2 pi n / (N - 1))
  kHann,      // 0.5 - 0.5 cos(2 pi n / (N - 1))
  kBlackman,  // 0.42 - 0.5 cos(2 pi n / (N - 1)) + 0.08 cos(4 pi n / (N - 1))
  kKaiser,    // I0(beta sqrt(1 - (2n / (N - 1) - 1)^2)) / I0(beta)
};

// Windows by their lower-case names (hamming, hann, blackman, kaiser, rectangular), as the
// CLI and the files take them; nullopt for another name.
std::optional<Window> WindowFromName(std::string_view name);
std::vector<std::string> WindowNames();

// The window's values over `length` points. Symmetric (periodic false) is the FIR design
// window above; periodic is the symmetric window of length + 1 without its last point, the
// "DFT-even" window spectral estimates use (SciPy's get_window default).
std::vector<double> WindowValues(Window window,
                                 std::size_t length,
                                 bool periodic = false,
                                 double kaiser_beta = 0.0);

// Linear-phase low-pass FIR by the window method: taps = order + 1 (order >= 1),
// h[n] = 2 fc / fs sinc(2 fc / fs (n - order / 2)) w[n], scaled to unit gain at DC (as
// SciPy's firwin and Matlab's fir1 do). `cutoff_hz` is the frequency of the ideal filter's
// edge, where the designed response is near -6 dB; 0 < cutoff_hz < fs / 2. Throws
// drillkit::Error otherwise.
//
// The thesis's depth filter is "32nd order, cutoff 0.1 Hz" at 10 Hz sampling. Read as
// Matlab's fir1(32, 0.1), 0.1 is a fraction of Nyquist: 0.5 Hz. kDepthFilterCutoffHz holds
// that reading; a literal 0.1 Hz is possible but 33 taps cannot reach it (docs/filters.md).
inline constexpr int kDepthFilterOrder = 32;
inline constexpr double kDepthFilterCutoffHz = 0.5;
// The largest order designed: an order of 1e8 once ran for minutes. 65536 taps are far past
// any filter drillkit applies (33 for depth, 401 in the FFT convolution's tests).
inline constexpr int kMaxFirOrder = 65536;
std::vector<double> FirLowPass(int order,
                               double cutoff_hz,
                               double sample_rate_hz,
                               Window window = Window::kHamming,
                               double kaiser_beta = 0.0);

// Causal FIR filtering in direct form, per sample or per block, with its history in the
// object. ProcessBlock runs in `kernels` (the active target's unless a test or bench
// chooses).
class FirFilter {
 public:
  explicit FirFilter(std::vector<double> taps, const FilterKernels& kernels = ActiveKernels());
  void Reset();
  // History as if the input had been `level` forever.
  void SetSteadyState(double level);
  double Process(double x);
  void ProcessBlock(std::span<const double> in, std::span<double> out);
  const std::vector<double>& taps() const { return taps_; }
  // Group delay of a linear-phase filter, in samples: (taps - 1) / 2.
  double delay_samples() const { return 0.5 * static_cast<double>(taps_.size() - 1); }

 private:
  std::vector<double> taps_;
  std::vector<double> reversed_;  // the taps last to first, for ProcessBlock's dot products
  std::vector<double> history_;   // circular, newest at position_
  std::vector<double> line_;      // ProcessBlock's straight copy of history and block
  std::size_t position_ = 0;
  const FilterKernels* kernels_;
};

}  // namespace drillkit::filters

#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "filters/fir.h"

namespace drillkit::filters {

// Welch's averaged periodogram, as scipy.signal.welch computes it with scaling='density',
// return_onesided=True and average='mean'.
struct WelchSettings {
  std::size_t segment_length = 256;  // nperseg, also the FFT length
  std::size_t overlap = 128;         // noverlap, < segment_length
  Window window = Window::kHann;     // periodic ("DFT-even"), as SciPy's get_window makes it
  double kaiser_beta = 0.0;
  bool remove_mean = true;  // detrend='constant': each segment's mean removed

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// One-sided power spectral density: density[k] at frequency_hz[k] = k fs / segment_length,
// k = 0 .. segment_length / 2, in (signal unit)^2 / Hz, so that its sum times resolution_hz
// is the signal's mean square (Parseval) for the mean-removed segments.
struct Spectrum {
  std::vector<double> frequency_hz;
  std::vector<double> density;
  double resolution_hz = 0.0;
  std::size_t segments = 0;  // segments averaged
  std::size_t skipped = 0;   // segments left out for holding a NaN (an invalid span)
};

// Streaming Welch estimate: samples arrive in blocks of any size, and only one segment is
// held, so a 2-hour 1 kHz vibration channel never sits in memory whole. A segment holding
// a NaN is left out and counted. Throws drillkit::Error for a segment shorter than 2, an
// overlap not below it, or a sample rate not positive.
class WelchEstimator {
 public:
  WelchEstimator(double sample_rate_hz, const WelchSettings& settings = {});
  ~WelchEstimator();
  WelchEstimator(WelchEstimator&&) noexcept;
  WelchEstimator& operator=(WelchEstimator&&) noexcept;

  void Add(std::span<const double> samples);
  // The average so far; throws drillkit::Error when no whole segment has been seen.
  Spectrum Result() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

Spectrum WelchPsd(std::span<const double> x,
                  double sample_rate_hz,
                  const WelchSettings& settings = {});

// RMS of the signal within [from_hz, to_hz]: the square root of the density summed over the
// bins in the band times the bin width (SciPy users write sqrt(sum(Pxx[band]) * df)).
// Throws drillkit::Error for an empty or reversed band.
double BandRms(const Spectrum& spectrum, double from_hz, double to_hz);

}  // namespace drillkit::filters

#include "filters/spectrum.h"

#include <cmath>
#include <complex>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/settings_check.h"
#include "filters/real_fft.h"

namespace drillkit::filters {

struct WelchEstimator::State {
  double sample_rate_hz;
  WelchSettings settings;
  std::vector<double> window;
  double scale;  // 1 / (fs sum w^2): SciPy's 'density' scaling
  RealFft fft;
  std::vector<double> pending;  // the samples of the segment being filled
  std::vector<double> sum;      // of |X_k|^2 over the segments taken
  std::size_t segments = 0;
  std::size_t skipped = 0;

  State(double fs, const WelchSettings& s)
      : sample_rate_hz(fs),
        settings(s),
        window(WindowValues(s.window, s.segment_length, true, s.kaiser_beta)),
        scale(1.0 / (fs * std::inner_product(window.begin(), window.end(), window.begin(), 0.0))),
        fft(s.segment_length),
        sum(s.segment_length / 2 + 1, 0.0) {
    pending.reserve(s.segment_length);
  }

  void TakeSegment() {
    bool finite = true;
    for (const double v : pending) finite = finite && std::isfinite(v);
    if (!finite) {
      ++skipped;
      return;
    }
    const double mean = settings.remove_mean
                            ? std::accumulate(pending.begin(), pending.end(), 0.0) /
                                  static_cast<double>(pending.size())
                            : 0.0;
    const std::span<double> time = fft.time();
    for (std::size_t n = 0; n < pending.size(); ++n) time[n] = (pending[n] - mean) * window[n];
    fft.Forward();
    const std::span<std::complex<double>> bins = fft.spectrum();
    for (std::size_t k = 0; k < bins.size(); ++k) sum[k] += std::norm(bins[k]);
    ++segments;
  }
};

WelchEstimator::WelchEstimator(double sample_rate_hz, const WelchSettings& settings) {
  if (!(sample_rate_hz > 0.0)) throw Error("the sample rate must be positive");
  settings.Validate();

  state_ = std::make_unique<State>(sample_rate_hz, settings);
}

WelchEstimator::~WelchEstimator() = default;
WelchEstimator::WelchEstimator(WelchEstimator&&) noexcept = default;
WelchEstimator& WelchEstimator::operator=(WelchEstimator&&) noexcept = default;

void WelchEstimator::Add(std::span<const double> samples) {
  State& s = *state_;
  const std::size_t length = s.settings.segment_length;
  const std::size_t step = length - s.settings.overlap;
  for (const double v : samples) {
    s.pending.push_back(v);
    if (s.pending.size() < length) continue;
    s.TakeSegment();
    s.pending.erase(s.pending.begin(), s.pending.begin() + static_cast<long>(step));
  }
}

Spectrum WelchEstimator::Result() const {
  const State& s = *state_;
  if (s.segments == 0) {
    throw Error("no whole Welch segment of " + std::to_string(s.settings.segment_length) +
                " valid samples" +
                (s.skipped ? " (" + std::to_string(s.skipped) + " held a NaN)" : std::string()));
  }
  const std::size_t length = s.settings.segment_length;
  Spectrum out;
  out.resolution_hz = s.sample_rate_hz / static_cast<double>(length);
  out.segments = s.segments;
  out.skipped = s.skipped;
  out.frequency_hz.resize(s.sum.size());
  out.density.resize(s.sum.size());
  for (std::size_t k = 0; k < s.sum.size(); ++k) {
    out.frequency_hz[k] = static_cast<double>(k) * out.resolution_hz;
    // One-sided: every bin but DC and (for an even length) Nyquist holds its mirror's power.
    const bool unpaired = k == 0 || (length % 2 == 0 && k == length / 2);
    out.density[k] = (unpaired ? 1.0 : 2.0) * s.scale * s.sum[k] / static_cast<double>(s.segments);
  }
  return out;
}

Spectrum WelchPsd(std::span<const double> x, double sample_rate_hz, const WelchSettings& settings) {
  WelchEstimator estimator(sample_rate_hz, settings);
  estimator.Add(x);
  return estimator.Result();
}

double BandRms(const Spectrum& spectrum, double from_hz, double to_hz) {
  if (!(from_hz >= 0.0 && to_hz > from_hz)) {
    throw Error("the band " + std::to_string(from_hz) + " to " + std::to_string(to_hz) +
                " Hz is empty or reversed");
  }
  double power = 0.0;
  for (std::size_t k = 0; k < spectrum.density.size(); ++k) {
    const double f = spectrum.frequency_hz[k];
    if (f >= from_hz && f <= to_hz) power += spectrum.density[k];
  }
  return std::sqrt(power * spectrum.resolution_hz);
}

void WelchSettings::Validate() const {
  SettingsCheck("Welch")
      .That(segment_length >= 2, "segment_length", "at least 2 samples")
      .That(overlap < segment_length, "overlap", "fewer samples than segment_length")
      .NonNegative(kaiser_beta, "kaiser_beta");
}

}  // namespace drillkit::filters

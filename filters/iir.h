#pragma once

#include <span>
#include <vector>

namespace drillkit::filters {

// One second-order section H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
// A first-order section has b2 = a2 = 0.
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

// A cascade of second-order sections; the overall gain lives in the first section.
using SosCoefficients = std::vector<Biquad>;

// Butterworth low-pass of `order` (1-20) with its -3 dB point at `cutoff_hz`, for signals
// sampled at `sample_rate_hz`: the analog prototype's poles at the pre-warped cutoff
// 2 fs tan(pi fc / fs), mapped by the bilinear transform, zeros at z = -1, unit gain at
// DC. Conjugate pole pairs make the sections, the poles nearest the unit circle last; an
// odd order's real pole makes a first-order first section. Throws drillkit::Error unless 0 <
// cutoff_hz < sample_rate_hz / 2.
SosCoefficients ButterworthLowPass(int order, double cutoff_hz, double sample_rate_hz);

// The thesis's presets (sections 5.1 and 6.2), defined here once.
// The 2-pole analog anti-alias filter at 3.6 Hz ahead of 10 Hz sampling (section 5.1).
inline constexpr int kAntiAliasOrder = 2;
inline constexpr double kAntiAliasCutoffHz = 3.6;
// The 4-pole 50 Hz digital low-pass of the 1 kHz dynamics series before decimation by 5
// (section 6.2).
inline constexpr int kDynamicsFilterOrder = 4;
inline constexpr double kDynamicsCutoffHz = 50.0;
// The anti-alias filter as the digital Butterworth that reproduces it at `sample_rate_hz`
// (the rate the recording was made at).
SosCoefficients AntiAliasPreset(double sample_rate_hz);
// The dynamics low-pass at `sample_rate_hz` (1 kHz in the thesis).
SosCoefficients DynamicsPreset(double sample_rate_hz = 1000.0);

// Runs a SOS cascade, direct form II transposed, one state pair per section. Create,
// Reset, Process per sample or ProcessBlock (in place allowed).
class SosFilter {
 public:
  explicit SosFilter(SosCoefficients sections);

  void Reset();
  // Sets the state to the steady state for a constant input `level` (SciPy's sosfilt_zi
  // times the level), so a signal that starts at `level` starts without a transient.
  void SetSteadyState(double level);
  double Process(double x);
  void ProcessBlock(std::span<const double> in, std::span<double> out);

  const SosCoefficients& sections() const { return sections_; }

 private:
  SosCoefficients sections_;
  std::vector<double> z1_;
  std::vector<double> z2_;
};

}  // namespace drillkit::filters

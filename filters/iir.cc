#include "filters/iir.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/error.h"

namespace drillkit::filters {

SosCoefficients ButterworthLowPass(int order, double cutoff_hz, double sample_rate_hz) {
  if (order < 1 || order > 20) throw Error("the Butterworth order must be from 1 to 20");
  if (!(sample_rate_hz > 0.0)) throw Error("the sample rate must be positive");
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz)) {
    throw Error("the cutoff " + std::to_string(cutoff_hz) +
                " Hz must lie between 0 and the Nyquist " + "frequency " +
                std::to_string(0.5 * sample_rate_hz) + " Hz");
  }
  const double fs2 = 2.0 * sample_rate_hz;
  const double warped = fs2 * std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  // Analog prototype poles in the upper half plane (and the real one for odd orders).
  std::vector<std::complex<double>> poles;
  for (int k = 0; k < order; ++k) {
    const double angle = std::numbers::pi * (2.0 * k + order + 1) / (2.0 * order);
    const std::complex<double> s = warped * std::polar(1.0, angle);
    if (s.imag() >= -1e-12 * warped) poles.push_back(s);
  }
  // Bilinear transform z = (2 fs + s) / (2 fs - s).
  std::vector<std::complex<double>> digital;
  for (const auto& s : poles) digital.push_back((fs2 + s) / (fs2 - s));
  // Nearest the unit circle last.
  std::sort(digital.begin(), digital.end(),
            [](const auto& a, const auto& b) { return std::abs(a) < std::abs(b); });
  SosCoefficients sections;
  bool first_order_done = false;
  for (const auto& p : digital) {
    Biquad q;
    if (std::abs(p.imag()) < 1e-12 && !first_order_done && order % 2 == 1) {
      q = {1.0, 1.0, 0.0, -p.real(), 0.0};
      first_order_done = true;
    } else {
      q = {1.0, 2.0, 1.0, -2.0 * p.real(), std::norm(p)};
    }
    sections.push_back(q);
  }
  // A real pole of an odd order goes first, as SciPy pairs it.
  std::stable_partition(sections.begin(), sections.end(),
                        [](const Biquad& q) { return q.b2 == 0.0; });
  // Unit DC gain, all of it in the first section.
  double dc = 1.0;
  for (const Biquad& q : sections) dc *= (q.b0 + q.b1 + q.b2) / (1.0 + q.a1 + q.a2);
  sections.front().b0 /= dc;
  sections.front().b1 /= dc;
  sections.front().b2 /= dc;
  return sections;
}

SosCoefficients AntiAliasPreset(double sample_rate_hz) {
  return ButterworthLowPass(kAntiAliasOrder, kAntiAliasCutoffHz, sample_rate_hz);
}

SosCoefficients DynamicsPreset(double sample_rate_hz) {
  return ButterworthLowPass(kDynamicsFilterOrder, kDynamicsCutoffHz, sample_rate_hz);
}

SosFilter::SosFilter(SosCoefficients sections)
    : sections_(std::move(sections)), z1_(sections_.size(), 0.0), z2_(sections_.size(), 0.0) {
  if (sections_.empty()) throw Error("a SOS filter needs at least one section");
}

void SosFilter::Reset() {
  std::fill(z1_.begin(), z1_.end(), 0.0);
  std::fill(z2_.begin(), z2_.end(), 0.0);
}

void SosFilter::SetSteadyState(double level) {
  // For a constant input u through a section in DF2T with output y = H(1) u:
  // z1 = b1 u - a1 y + z2, z2 = b2 u - a2 y.
  double u = level;
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const Biquad& q = sections_[i];
    const double y = u * (q.b0 + q.b1 + q.b2) / (1.0 + q.a1 + q.a2);
    z2_[i] = q.b2 * u - q.a2 * y;
    z1_[i] = q.b1 * u - q.a1 * y + z2_[i];
    u = y;
  }
}

double SosFilter::Process(double x) {
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const Biquad& q = sections_[i];
    const double y = q.b0 * x + z1_[i];
    z1_[i] = q.b1 * x - q.a1 * y + z2_[i];
    z2_[i] = q.b2 * x - q.a2 * y;
    x = y;
  }
  return x;
}

void SosFilter::ProcessBlock(std::span<const double> in, std::span<double> out) {
  if (out.size() < in.size()) throw std::logic_error("the output block is shorter than the input");
  // Section by section over the whole block, the state in locals: the same arithmetic as
  // Process in the same order, but the compiler keeps the state in registers, about three
  // times faster than sample by sample.
  const double* source = in.data();
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const Biquad q = sections_[i];
    double z1 = z1_[i], z2 = z2_[i];
    for (std::size_t k = 0; k < in.size(); ++k) {
      const double x = source[k];
      const double y = q.b0 * x + z1;
      z1 = q.b1 * x - q.a1 * y + z2;
      z2 = q.b2 * x - q.a2 * y;
      out[k] = y;
    }
    z1_[i] = z1, z2_[i] = z2;
    source = out.data();  // in place from the second section on
  }
  if (sections_.empty()) std::copy(in.begin(), in.end(), out.begin());
}

}  // namespace drillkit::filters

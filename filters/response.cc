#include "filters/response.h"

#include <cmath>
#include <functional>
#include <numbers>

namespace drillkit::filters {
namespace {

using Complex = std::complex<double>;

LowPassSummary SummarizeMagnitude(const std::function<Complex(double)>& h, double fs) {
  LowPassSummary s;
  s.dc_gain = std::abs(h(0.0));
  const auto first_below = [&](double db) {
    const double target = s.dc_gain * std::pow(10.0, db / 20.0);
    const int grid = 4096;
    double low = 0.0;
    for (int i = 1; i <= grid; ++i) {
      const double f = 0.5 * fs * i / grid;
      if (std::abs(h(f)) <= target) {
        double high = f;
        while (high - low > 1e-9 * fs) {
          const double mid = 0.5 * (low + high);
          (std::abs(h(mid)) <= target ? high : low) = mid;
        }
        return 0.5 * (low + high);
      }
      low = f;
    }
    return 0.5 * fs;
  };
  s.minus3db_hz = first_below(-3.0);
  s.minus6db_hz = first_below(-6.0);
  const double dw = 1e-6;  // rad/sample
  const double f = dw * fs / (2.0 * std::numbers::pi);
  const double phase = std::arg(h(f) / h(-f));
  s.group_delay_samples = -phase / (2.0 * dw);
  return s;
}

}  // namespace

Complex Response(const SosCoefficients& sos, double f_hz, double fs) {
  const Complex z1 = std::polar(1.0, -2.0 * std::numbers::pi * f_hz / fs);  // z^-1
  Complex h = 1.0;
  for (const Biquad& q : sos) {
    h *= (q.b0 + z1 * (q.b1 + z1 * q.b2)) / (1.0 + z1 * (q.a1 + z1 * q.a2));
  }
  return h;
}

Complex Response(std::span<const double> taps, double f_hz, double fs) {
  const Complex z1 = std::polar(1.0, -2.0 * std::numbers::pi * f_hz / fs);
  Complex h = 0.0;
  for (std::size_t k = taps.size(); k-- > 0;) h = h * z1 + taps[k];
  return h;
}

LowPassSummary Summarize(const SosCoefficients& sos, double fs) {
  return SummarizeMagnitude([&](double f) { return Response(sos, f, fs); }, fs);
}

LowPassSummary Summarize(std::span<const double> taps, double fs) {
  return SummarizeMagnitude([&](double f) { return Response(taps, f, fs); }, fs);
}

}  // namespace drillkit::filters

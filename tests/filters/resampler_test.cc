// The interpolating resampler against closed forms: a sinusoid through the anti-alias filter is
// that filter's steady-state response (gain and phase from the sections' transfer function,
// computed here), sampled at the output instants; a constant passes exactly.
#include "filters/resampler.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.h"
#include "filters/decimator.h"

namespace drillkit::filters {
namespace {

// H(e^{j w}) of the cascade, from each section's (b0 + b1 z^-1 + b2 z^-2) /
// (1 + a1 z^-1 + a2 z^-2).
std::complex<double> CascadeResponse(const SosCoefficients& sos, double f_hz, double fs_hz) {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * std::numbers::pi * f_hz / fs_hz);
  std::complex<double> h = 1.0;
  for (const Biquad& q : sos) {
    h *= (q.b0 + q.b1 * z1 + q.b2 * z1 * z1) / (1.0 + q.a1 * z1 + q.a2 * z1 * z1);
  }
  return h;
}

// Whole ratios (to a text log's rounding) are decimated, the rest interpolated.
TEST(InterpolatingResampler, WholeRatiosAreTold) {
  EXPECT_TRUE(IsWholeRatio(100.0));
  EXPECT_TRUE(IsWholeRatio(100.00005));  // 1 kHz from times rounded to the microsecond
  EXPECT_FALSE(IsWholeRatio(2.5));
  EXPECT_FALSE(IsWholeRatio(100.01));
}

// 1 Hz and 3 Hz through the 3.6 Hz anti-alias filter at 25 Hz, to 10 Hz (2.5 inputs an output):
// each output equals A |H| sin(2 pi f t_m + arg H), t_m = (m + 1) 2.5 - 1 input samples. The
// interpolator is a 126-sample Kaiser (beta 8) sinc cut off at 4.5 Hz, its transition 4-5 Hz:
// its passband error to 3 Hz is below 1e-4 of the amplitude, so 2e-4 is allowed; the first
// and last 40 outputs (the filter's start, the held end) are left out.
TEST(InterpolatingResampler, SinusoidIsTheFiltersSteadyStateResponse) {
  const double fs_hz = 25.0;
  const SosCoefficients sos = ButterworthLowPass(2, 3.6, fs_hz);
  for (const double f_hz : {1.0, 3.0}) {
    SCOPED_TRACE(f_hz);
    const std::complex<double> h = CascadeResponse(sos, f_hz, fs_hz);
    std::vector<double> x(2500);
    for (std::size_t k = 0; k < x.size(); ++k) {
      x[k] = 2.0 * std::sin(2.0 * std::numbers::pi * f_hz * static_cast<double>(k) / fs_hz);
    }
    InterpolatingResampler resampler(2.5, sos, fs_hz);
    std::vector<double> y;
    resampler.ProcessBlock(x, y);
    resampler.Flush(y);
    ASSERT_EQ(y.size(), 1000u);  // t_m <= 2499 for m < 1000
    for (std::size_t m = 40; m + 40 < y.size(); ++m) {
      const double t_s = (static_cast<double>(m + 1) * 2.5 - 1.0) / fs_hz;
      const double expected =
          2.0 * std::abs(h) * std::sin(2.0 * std::numbers::pi * f_hz * t_s + std::arg(h));
      ASSERT_NEAR(y[m], expected, 2e-4 * 2.0) << m;
    }
  }
}

// A constant passes exactly from the first output (the taps of every phase sum to 1, the
// filter starts steady), in any block split, and the outputs do not depend on the split.
TEST(InterpolatingResampler, ConstantExactAndBlocksDoNotMatter) {
  const double fs_hz = 48.0;
  const SosCoefficients sos = ButterworthLowPass(2, 3.6, fs_hz);
  InterpolatingResampler steady(4.8, sos, fs_hz);
  steady.SetSteadyState(-3.25);
  std::vector<double> out;
  steady.ProcessBlock(std::vector<double>(480, -3.25), out);
  steady.Flush(out);
  ASSERT_EQ(out.size(), 100u);
  for (const double v : out) EXPECT_NEAR(v, -3.25, 1e-12);

  std::vector<double> x(1000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::sin(0.05 * static_cast<double>(k)) + k % 7;
  InterpolatingResampler whole(4.8, sos, fs_hz);
  std::vector<double> a;
  whole.ProcessBlock(x, a);
  whole.Flush(a);
  InterpolatingResampler pieces(4.8, sos, fs_hz);
  std::vector<double> b;
  for (std::size_t start = 0; start < x.size(); start += 13) {
    pieces.ProcessBlock(std::span(x).subspan(start, std::min<std::size_t>(13, x.size() - start)),
                        b);
  }
  pieces.Flush(b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.size(), 208u);  // t_m = (m + 1) 24 / 5 - 1 <= 999 for m < 208
}

// A whole ratio makes the Decimator, whose outputs are its own; an anti-alias filter above
// the output's Nyquist is refused.
TEST(InterpolatingResampler, WholeRatioIsTheDecimatorAndBadFiltersAreRefused) {
  const SosCoefficients sos = ButterworthLowPass(2, 3.6, 100.0);
  const auto made = MakeResampler(10.0, 100.0, sos);
  EXPECT_NE(dynamic_cast<Decimator*>(made.get()), nullptr);
  const auto interpolating = MakeResampler(2.5, 25.0, ButterworthLowPass(2, 3.6, 25.0));
  EXPECT_NE(dynamic_cast<InterpolatingResampler*>(interpolating.get()), nullptr);
  // 3.6 Hz at 12.5 Hz to 5 Hz (2.5 inputs an output): the new Nyquist is 2.5 Hz.
  EXPECT_THROW(InterpolatingResampler(2.5, ButterworthLowPass(2, 3.6, 12.5), 12.5), Error);
  EXPECT_THROW(MakeResampler(0.5, 10.0, sos), Error);
}

}  // namespace
}  // namespace drillkit::filters

#include "filters/zero_phase.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.h"
#include "core/json_reader.h"
#include "filters/fir.h"
#include "filters/response.h"
#include "tests/filters/test_signal.h"
#include "tests/test_support.h"

namespace drillkit::filters {
namespace {

std::vector<double> TestSignal(int n, double fs) {
  return testing::GoldenTestSignal(n, fs);
}

void ExpectClose(const std::vector<double>& got, const nlohmann::json& want, double tolerance) {
  const auto expected = want.get<std::vector<double>>();
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_NEAR(got[i], expected[i], tolerance) << i;
}

// Against scipy.signal.sosfiltfilt / filtfilt (tests/filters/golden/filtfilt.json), 1e-10.
TEST(FiltFilt, MatchesScipy) {
  const auto golden = testing::FilterGolden("filtfilt.json");
  const auto x = TestSignal(300, 10.0);
  const auto& cases = golden["cases"];
  ExpectClose(FiltFilt(ButterworthLowPass(2, 3.6, 10.0), x),
              cases["sosfiltfilt_butter2_3.6hz_default"]["output"], 1e-10);
  ExpectClose(FiltFilt(ButterworthLowPass(5, 0.8, 10.0), x),
              cases["sosfiltfilt_butter5_0.8hz_default"]["output"], 1e-10);
  const auto taps = FirLowPass(32, 0.5, 10.0);
  ExpectClose(FiltFilt(taps, x), cases["filtfilt_fir32_0.5hz_default"]["output"], 1e-10);
  ASSERT_EQ(PadLength(taps, EdgePolicy::kMatlab), 96u);
  ExpectClose(FiltFilt(taps, x, EdgePolicy::kMatlab),
              cases["filtfilt_fir32_0.5hz_matlab_padlen"]["output"], 1e-10);
}

// Zero phase: a sine well inside the pass band comes out with no shift, scaled by |H|^2.
TEST(FiltFilt, NoPhaseShift) {
  const auto sos = ButterworthLowPass(4, 2.0, 100.0);
  std::vector<double> x(2000);
  for (std::size_t k = 0; k < x.size(); ++k)
    x[k] = std::sin(2 * std::numbers::pi * 0.5 * k / 100.0);
  const auto y = FiltFilt(sos, x);
  const double gain = std::norm(Response(sos, 0.5, 100.0));
  for (std::size_t k = 500; k < 1500; ++k) EXPECT_NEAR(y[k], gain * x[k], 1e-6) << k;
}

TEST(FiltFilt, RecordNotLongerThanThePaddingIsRefused) {
  const auto taps = FirLowPass(32, 0.5, 10.0);
  const std::vector<double> short_record(99, 1.0);
  EXPECT_THAT([&] { FiltFilt(taps, short_record); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr(
                  "the record (99 samples) must be longer than the padding (99 samples)")));
  EXPECT_EQ(FiltFilt(taps, short_record, EdgePolicy::kNone).size(), 99u);
}

// Delay compensation: a ramp through a symmetric FIR (unit DC gain) comes out as the ramp
// itself, exactly, where the filter sees only the ramp (away from the held ends).
TEST(FilterDelayCompensated, RampComesOutAligned) {
  const auto taps = FirLowPass(kDepthFilterOrder, kDepthFilterCutoffHz, 10.0);
  std::vector<double> ramp(200);
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = 0.01 * static_cast<double>(k);
  const auto y = FilterDelayCompensated(taps, ramp);
  ASSERT_EQ(y.size(), ramp.size());
  for (std::size_t k = 16; k + 16 < ramp.size(); ++k) EXPECT_NEAR(y[k], ramp[k], 1e-12) << k;
  EXPECT_THROW(FilterDelayCompensated(std::vector<double>{0.5, 0.5}, ramp), Error);
}

// The streamed form against the convolution with the record held at its first value before it
// and its last after: output n is sum_j h[j] x[n + delay - j], one output per input, each
// `delay` inputs late, the last `delay` at Finish; records shorter than the delay too.
TEST(DelayCompensatedFir, GivesEachOutputDelayInputsLateAsTheHeldRecordsConvolution) {
  const auto taps = FirLowPass(kDepthFilterOrder, kDepthFilterCutoffHz, 10.0);
  for (const std::size_t length : {1u, 5u, 16u, 17u, 300u}) {
    SCOPED_TRACE(length);
    std::vector<double> x(length);
    for (std::size_t k = 0; k < length; ++k) x[k] = std::sin(0.37 * static_cast<double>(k)) + 3.0;
    DelayCompensatedFir filter(taps);
    ASSERT_EQ(filter.delay(), 16u);
    std::vector<double> y;
    for (std::size_t n = 0; n < length; ++n) {
      filter.Push(x[n], y);
      EXPECT_EQ(y.size(), n + 1 > 16 ? n + 1 - 16 : 0u);
    }
    filter.Finish(y);
    ASSERT_EQ(y.size(), length);
    const auto held = [&](long i) {
      return x[static_cast<std::size_t>(std::clamp(i, 0L, static_cast<long>(length) - 1))];
    };
    for (std::size_t n = 0; n < length; ++n) {
      double expected = 0.0;
      for (std::size_t j = 0; j < taps.size(); ++j) {
        expected += taps[j] * held(static_cast<long>(n + 16) - static_cast<long>(j));
      }
      // The circular history sums the same products in another order: a few ulps of 4.
      EXPECT_NEAR(y[n], expected, 1e-14) << n;
    }
  }
  EXPECT_THROW(DelayCompensatedFir(std::vector<double>{0.5, 0.5}), Error);
}

}  // namespace
}  // namespace drillkit::filters

#include "filters/decimator.h"

namespace drillkit::filters {
namespace {

// Decimation keeps every factor-th filtered sample, the same in any block split.
TEST(Decimator, EveryFactorthFilteredSampleAnyBlocks) {
  const auto sos = ButterworthLowPass(2, 3.6, 100.0);
  const auto x = TestSignal(1000, 100.0);
  SosFilter reference(sos);
  std::vector<double> filtered(x.size());
  reference.ProcessBlock(x, filtered);
  Decimator whole(10, sos, 100.0);
  std::vector<double> a;
  whole.ProcessBlock(x, a);
  Decimator pieces(10, sos, 100.0);
  std::vector<double> b;
  for (std::size_t start = 0; start < x.size(); start += 37) {
    pieces.ProcessBlock(std::span(x).subspan(start, std::min<std::size_t>(37, x.size() - start)),
                        b);
  }
  ASSERT_EQ(a.size(), 100u);
  EXPECT_EQ(a, b);
  // The block state-space form sums in another order than the per-sample cascade: the two
  // agree to rounding (a few 1e-16 relative per step, 1e-13 allowed).
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], filtered[10 * k + 9], 1e-13) << k;
}

// The 4th-order dynamics filter at 1 kHz decimated by 5 (section 6.2), and a steady start:
// a constant input comes out constant from the first output.
TEST(Decimator, DynamicsPresetAndSteadyState) {
  const auto sos = DynamicsPreset();
  const auto x = TestSignal(5000, 1000.0);
  SosFilter reference(sos);
  reference.SetSteadyState(x[0]);
  std::vector<double> filtered(x.size());
  reference.ProcessBlock(x, filtered);
  Decimator decimator(5, sos, 1000.0);
  decimator.SetSteadyState(x[0]);
  std::vector<double> y;
  decimator.ProcessBlock(x, y);
  ASSERT_EQ(y.size(), 1000u);
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], filtered[5 * k + 4], 1e-12) << k;

  // An order and factor without a compiled-in kernel: 5 poles (a first-order section),
  // factor 7.
  const auto odd = ButterworthLowPass(5, 20.0, 1000.0);
  SosFilter odd_reference(odd);
  odd_reference.ProcessBlock(x, filtered);
  Decimator odd_decimator(7, odd, 1000.0);
  std::vector<double> z;
  odd_decimator.ProcessBlock(x, z);
  ASSERT_EQ(z.size(), x.size() / 7);
  for (std::size_t k = 0; k < z.size(); ++k) EXPECT_NEAR(z[k], filtered[7 * k + 6], 1e-12) << k;

  Decimator steady(100, AntiAliasPreset(1000.0), 1000.0);
  steady.SetSteadyState(-2.5);
  std::vector<double> out;
  steady.ProcessBlock(std::vector<double>(1000, -2.5), out);
  for (const double v : out) EXPECT_NEAR(v, -2.5, 1e-12);
  steady.Reset();
  out.clear();
  steady.ProcessBlock(std::vector<double>(99, 1.0), out);
  EXPECT_TRUE(out.empty());  // the first output is at input 99
  steady.ProcessBlock(std::vector<double>(1, 1.0), out);
  EXPECT_EQ(out.size(), 1u);
}

TEST(Decimator, RefusesAnAntiAliasFilterAboveTheNewNyquist) {
  // 3.6 Hz at 100 Hz decimated by 20: the new Nyquist is 2.5 Hz.
  EXPECT_THAT(
      [] { Decimator(20, ButterworthLowPass(2, 3.6, 100.0), 100.0); },
      ::testing::ThrowsMessage<Error>(::testing::HasSubstr("above the new Nyquist frequency 2.5")));
  EXPECT_THROW(Decimator(0, ButterworthLowPass(2, 3.6, 100.0), 100.0), Error);
}

}  // namespace
}  // namespace drillkit::filters

// FFT overlap-save against the direct form (1e-9 relative, the bound; the
// difference is rounding, about 1e-15) and against SciPy's lfilter / filtfilt with a 401-tap
// FIR (tests/filters/golden/long_fir.json, 1e-10).
#include "filters/fft_convolution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"
#include "filters/fir.h"
#include "filters/zero_phase.h"
#include "tests/filters/test_signal.h"

namespace drillkit::filters {
namespace {

std::vector<double> Noise(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = normal(rng);
  return x;
}

double MaxAbs(const std::vector<double>& x) {
  double m = 0.0;
  for (const double v : x) m = std::max(m, std::abs(v));
  return m;
}

void ExpectRelativelyClose(const std::vector<double>& got,
                           const std::vector<double>& want,
                           double relative) {
  ASSERT_EQ(got.size(), want.size());
  const double tolerance = relative * MaxAbs(want);
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_NEAR(got[i], want[i], tolerance) << i;
}

// Any tap count and any block size: streaming overlap-save gives the direct form's output.
TEST(FftConvolver, MatchesTheDirectFormForAnyBlocks) {
  const auto x = Noise(5000, 1);
  for (const std::size_t taps : {1u, 2u, 33u, 128u, 401u}) {
    const auto h = Noise(taps, static_cast<unsigned>(taps));
    std::vector<double> direct(x.size());
    FirFilter(h).ProcessBlock(x, direct);
    for (const std::size_t block : {1u, 7u, 1000u, 5000u}) {
      SCOPED_TRACE(std::to_string(taps) + " taps, blocks of " + std::to_string(block));
      FftConvolver fft(h);
      std::vector<double> y(x.size());
      for (std::size_t at = 0; at < x.size(); at += block) {
        const std::size_t count = std::min(block, x.size() - at);
        fft.ProcessBlock(std::span(x).subspan(at, count), std::span(y).subspan(at, count));
      }
      ExpectRelativelyClose(y, direct, 1e-9);
    }
  }
}

// FirFilter's per-sample and block paths share one history: any mix of them gives the
// per-sample output (to rounding: the block path sums in another order).
TEST(FirFilter, SampleAndBlockCallsShareTheHistory) {
  const auto x = Noise(700, 5);
  const auto h = FirLowPass(32, 0.5, 10.0);
  FirFilter per_sample(h), mixed(h);
  std::vector<double> want(x.size()), got(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) want[k] = per_sample.Process(x[k]);
  std::size_t at = 0;
  for (const std::size_t run : {5u, 100u, 1u, 1u, 250u, 3u, 340u}) {
    if (run % 2 == 1) {
      for (std::size_t k = at; k < at + run; ++k) got[k] = mixed.Process(x[k]);
    } else {
      mixed.ProcessBlock(std::span(x).subspan(at, run), std::span(got).subspan(at, run));
    }
    at += run;
  }
  ASSERT_EQ(at, x.size());
  ExpectRelativelyClose(got, want, 1e-14);
}

// In steady state at a level the output is the level times the DC gain from the first
// sample on, as for FirFilter::SetSteadyState.
TEST(FftConvolver, SteadyStateHistory) {
  const auto h = FirLowPass(200, 5.0, 100.0);
  FftConvolver fft(h);
  fft.SetSteadyState(3.0);
  const std::vector<double> x(500, 3.0);
  std::vector<double> y(x.size());
  fft.ProcessBlock(x, y);
  for (const double v : y) ASSERT_NEAR(v, 3.0, 1e-12);
  fft.Reset();
  fft.ProcessBlock(x, y);
  EXPECT_NEAR(y[0], 3.0 * h[0], 1e-15);
}

TEST(FftConvolver, FftLengthMustBeAPowerOfTwoAboveTheTaps) {
  EXPECT_THROW(FftConvolver(std::vector<double>(64, 1.0), 64), Error);
  EXPECT_THROW(FftConvolver(std::vector<double>(10, 1.0), 100), Error);
  EXPECT_THROW(FftConvolver(std::vector<double>{}), Error);
  EXPECT_EQ(FftConvolver(std::vector<double>(10, 1.0), 128).fft_size(), 128u);
}

// The choice: the thesis's 33-tap depth FIR stays direct; long filters over long records
// go by FFT; a long filter over a record shorter than one FFT block stays direct.
TEST(ChooseConvolutionMethod, ShortFiltersDirectLongOnesByFft) {
  EXPECT_EQ(ChooseConvolutionMethod(33, 10'000'000), ConvolutionMethod::kDirect);
  EXPECT_EQ(ChooseConvolutionMethod(401, 100'000), ConvolutionMethod::kFft);
  EXPECT_EQ(ChooseConvolutionMethod(401, 20), ConvolutionMethod::kDirect);
  EXPECT_EQ(ChooseConvolutionMethod(1, 100'000), ConvolutionMethod::kDirect);
  // The FFT length per tap count is at least twice the taps, a power of two.
  for (const std::size_t taps : {2u, 33u, 401u, 4000u}) {
    const std::size_t n = OverlapSaveFftSize(taps);
    EXPECT_GE(n, 2 * taps);
    EXPECT_EQ(n & (n - 1), 0u);
  }
}

TEST(Convolve, BothMethodsMatchScipyLfilter) {
  const auto golden = testing::FilterGolden("long_fir.json");
  const auto taps = golden["taps"].get<std::vector<double>>();
  const auto x = testing::GoldenTestSignal(3000, 1000.0);
  const auto want = golden["cases"]["lfilter"].get<std::vector<double>>();
  ExpectRelativelyClose(Convolve(taps, x, ConvolutionMethod::kFft), want, 1e-10);
  ExpectRelativelyClose(Convolve(taps, x, ConvolutionMethod::kDirect), want, 1e-10);
  ExpectRelativelyClose(Convolve(taps, x), want, 1e-10);
}

// Forward-backward filtering with the long FIR takes the FFT path.
TEST(Convolve, LongFirFiltFiltMatchesScipy) {
  const auto golden = testing::FilterGolden("long_fir.json");
  const auto taps = golden["taps"].get<std::vector<double>>();
  ASSERT_EQ(ChooseConvolutionMethod(taps.size(), 3000 + 6 * taps.size()), ConvolutionMethod::kFft);
  ExpectRelativelyClose(FiltFilt(taps, testing::GoldenTestSignal(3000, 1000.0)),
                        golden["cases"]["filtfilt_default"].get<std::vector<double>>(), 1e-10);
}

}  // namespace
}  // namespace drillkit::filters

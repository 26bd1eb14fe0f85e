// Filter design against SciPy golden vectors (tests/filters/golden/, made by
// make_golden.py with Debian's python3-scipy) and against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/json_reader.h"
#include "filters/fir.h"
#include "filters/iir.h"
#include "filters/response.h"
#include "tests/filters/test_signal.h"
#include "tests/test_support.h"

namespace drillkit::filters {
namespace {

std::vector<double> TestSignal(int n, double fs) {
  return testing::GoldenTestSignal(n, fs);
}

Window WindowNamed(const std::string& name) {
  if (name == "hamming") return Window::kHamming;
  if (name == "hann") return Window::kHann;
  if (name == "blackman") return Window::kBlackman;
  if (name == "kaiser") return Window::kKaiser;
  return Window::kRectangular;
}

TEST(FirLowPass, MatchesScipyFirwinTapsAndOutput) {
  const auto golden = testing::FilterGolden("firwin.json");
  for (const auto& [name, g] : golden["filters"].items()) {
    SCOPED_TRACE(name);
    const auto taps = FirLowPass(g["numtaps"].get<int>() - 1, g["cutoff_hz"], g["fs_hz"],
                                 WindowNamed(g["window"]), g["kaiser_beta"]);
    const auto expected = g["taps"].get<std::vector<double>>();
    ASSERT_EQ(taps.size(), expected.size());
    for (std::size_t i = 0; i < taps.size(); ++i) EXPECT_NEAR(taps[i], expected[i], 1e-12) << i;
    FirFilter filter(taps);
    const auto x = TestSignal(400, g["fs_hz"]);
    std::vector<double> y(x.size());
    filter.ProcessBlock(x, y);
    const auto want = g["filtered"].get<std::vector<double>>();
    for (std::size_t i = 0; i < y.size(); ++i) ASSERT_NEAR(y[i], want[i], 1e-10) << i;
  }
}

TEST(ButterworthLowPass, MatchesScipyButterOutputAndResponse) {
  const auto golden = testing::FilterGolden("butter_sos.json");
  for (const auto& [name, g] : golden["filters"].items()) {
    SCOPED_TRACE(name);
    const double fs = g["fs_hz"];
    const auto sos = ButterworthLowPass(g["order"], g["cutoff_hz"], fs);
    EXPECT_EQ(sos.size(), g["sos"].size());
    SosFilter filter(sos);
    const auto x = TestSignal(600, fs);
    std::vector<double> y(x.size());
    filter.ProcessBlock(x, y);
    const auto want = g["filtered"].get<std::vector<double>>();
    for (std::size_t i = 0; i < y.size(); ++i) ASSERT_NEAR(y[i], want[i], 1e-10) << i;
    const auto freqs = g["response_hz"].get<std::vector<double>>();
    const auto mags = g["response_abs"].get<std::vector<double>>();
    for (std::size_t i = 0; i < freqs.size(); ++i) {
      EXPECT_NEAR(std::abs(Response(sos, freqs[i], fs)), mags[i], 1e-10) << freqs[i];
    }
  }
  // A single section: the coefficients themselves.
  const auto& single = golden["filters"]["anti_alias_2_3.6hz_at_10hz"]["sos"][0];
  const auto sos = AntiAliasPreset(10.0);
  ASSERT_EQ(sos.size(), 1u);
  EXPECT_NEAR(sos[0].b0, single[0].get<double>(), 1e-14);
  EXPECT_NEAR(sos[0].b1, single[1].get<double>(), 1e-14);
  EXPECT_NEAR(sos[0].a1, single[4].get<double>(), 1e-14);
  EXPECT_NEAR(sos[0].a2, single[5].get<double>(), 1e-14);
}

// The bilinear Butterworth's magnitude in closed form:
// |H|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2 n)).
TEST(ButterworthLowPass, SpectralMaskIsTheClosedForm) {
  for (const int order : {1, 2, 3, 4, 7}) {
    for (const double fc : {0.5, 3.6, 12.0}) {
      const double fs = 40.0;
      const auto sos = ButterworthLowPass(order, fc, fs);
      for (double f = 0.0; f < 0.5 * fs; f += 0.37) {
        const double r = std::tan(std::numbers::pi * f / fs) / std::tan(std::numbers::pi * fc / fs);
        EXPECT_NEAR(std::abs(Response(sos, f, fs)), 1.0 / std::sqrt(1.0 + std::pow(r, 2 * order)),
                    1e-12)
            << order << " " << fc << " " << f;
      }
      const LowPassSummary s = Summarize(sos, fs);
      EXPECT_NEAR(s.dc_gain, 1.0, 1e-12);
      // -3 dB is 10^(-3/20), a hair below the 1/sqrt(2) at fc exactly.
      const double r3 = std::pow(std::pow(10.0, 0.3) - 1.0, 1.0 / (2.0 * order));
      EXPECT_NEAR(s.minus3db_hz,
                  fs / std::numbers::pi * std::atan(r3 * std::tan(std::numbers::pi * fc / fs)),
                  1e-6);
    }
  }
}

// The thesis's depth filter (section 5.1), read both ways (docs/filters.md).
TEST(DepthFilter, BothReadingsOfTheCutoff) {
  const auto matlab = FirLowPass(kDepthFilterOrder, kDepthFilterCutoffHz, 10.0);
  const LowPassSummary m = Summarize(matlab, 10.0);
  EXPECT_EQ(matlab.size(), 33u);
  EXPECT_NEAR(m.dc_gain, 1.0, 1e-12);
  EXPECT_NEAR(m.minus6db_hz, 0.5, 0.02);  // a window design is -6 dB near its edge
  EXPECT_NEAR(m.group_delay_samples, 16.0, 1e-6);
  // A literal 0.1 Hz cannot be reached with 33 taps: the response is -6 dB near 0.29 Hz.
  const LowPassSummary literal = Summarize(FirLowPass(32, 0.1, 10.0), 10.0);
  EXPECT_GT(literal.minus6db_hz, 0.25);
  EXPECT_LT(literal.minus6db_hz, 0.33);
}

TEST(Filters, SteadyStateStartsWithoutTransient) {
  SosFilter iir(DynamicsPreset());
  iir.SetSteadyState(2.5);
  FirFilter fir(FirLowPass(32, 0.5, 10.0));
  fir.SetSteadyState(2.5);
  for (int k = 0; k < 50; ++k) {
    EXPECT_NEAR(iir.Process(2.5), 2.5, 1e-12);
    EXPECT_NEAR(fir.Process(2.5), 2.5, 1e-12);
  }
  // From rest, the first output of a DF2T cascade is the product of the b0s times the input.
  iir.Reset();
  double b0 = 1.0;
  for (const Biquad& q : iir.sections()) b0 *= q.b0;
  EXPECT_NEAR(iir.Process(2.5), 2.5 * b0, 1e-15);
}

TEST(Filters, RejectCutoffsAtOrAboveNyquistAndBadOrders) {
  EXPECT_THROW(ButterworthLowPass(2, 5.0, 10.0), Error);
  EXPECT_THROW(ButterworthLowPass(0, 1.0, 10.0), Error);
  EXPECT_THROW(ButterworthLowPass(2, 0.0, 10.0), Error);
  EXPECT_THROW(FirLowPass(32, 6.0, 10.0), Error);
  EXPECT_THROW(FirLowPass(0, 1.0, 10.0), Error);
}

}  // namespace
}  // namespace drillkit::filters

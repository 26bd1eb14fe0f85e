// Welch PSD against scipy.signal.welch (tests/filters/golden/welch.json, 1e-10 of the peak
// density) and against closed forms: Parseval for a rectangular window, the RMS of a
// bin-centred sine in its band.
#include "filters/spectrum.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "core/error.h"
#include "tests/filters/test_signal.h"

namespace drillkit::filters {
namespace {

Window WindowNamed(const std::string& name) {
  if (name == "hamming") return Window::kHamming;
  if (name == "blackman") return Window::kBlackman;
  return Window::kHann;
}

TEST(WelchPsd, MatchesScipyWelch) {
  const auto golden = testing::FilterGolden("welch.json");
  const auto x = golden["x"].get<std::vector<double>>();
  for (const auto& [name, g] : golden["cases"].items()) {
    SCOPED_TRACE(name);
    WelchSettings settings;
    settings.window = WindowNamed(g["window"]);
    settings.segment_length = g["nperseg"];
    settings.overlap = g["noverlap"];
    const Spectrum s = WelchPsd(x, golden["fs_hz"], settings);
    const auto f = g["frequency_hz"].get<std::vector<double>>();
    const auto pxx = g["density"].get<std::vector<double>>();
    ASSERT_EQ(s.density.size(), pxx.size());
    const double peak = *std::max_element(pxx.begin(), pxx.end());
    for (std::size_t k = 0; k < pxx.size(); ++k) {
      ASSERT_NEAR(s.frequency_hz[k], f[k], 1e-9) << k;
      ASSERT_NEAR(s.density[k], pxx[k], 1e-10 * peak) << k;
    }
  }
}

// With a rectangular window and no overlap, the density summed times the bin width is
// exactly the mean square of the mean-removed segments (Parseval).
TEST(WelchPsd, ParsevalWithARectangularWindow) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(2.0, 0.7);
  std::vector<double> x(4096);
  for (double& v : x) v = normal(rng);
  WelchSettings settings;
  settings.window = Window::kRectangular;
  settings.segment_length = 512;
  settings.overlap = 0;
  const Spectrum s = WelchPsd(x, 250.0, settings);
  ASSERT_EQ(s.segments, 8u);
  double mean_square = 0.0;
  for (std::size_t seg = 0; seg < 8; ++seg) {
    const auto first = x.begin() + static_cast<long>(seg * 512);
    const double mean = std::accumulate(first, first + 512, 0.0) / 512.0;
    for (auto it = first; it != first + 512; ++it) mean_square += (*it - mean) * (*it - mean);
  }
  mean_square /= 4096.0;
  EXPECT_NEAR(BandRms(s, 0.0, 125.0), std::sqrt(mean_square), 1e-12);
}

// A bin-centred sine of amplitude A with a Hann window: its power lies in its bin and the
// two beside it, and the band RMS around it is A / sqrt(2) exactly; a band away from it
// holds only the second sine.
TEST(BandRms, SineAmplitudeInItsBand) {
  const double fs = 1000.0;
  std::vector<double> x(8192);
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double t = static_cast<double>(n) / fs;
    x[n] = 1.5 * std::sin(2 * std::numbers::pi * 125.0 * t) +
           0.2 * std::sin(2 * std::numbers::pi * 312.5 * t);
  }
  WelchSettings settings;
  settings.segment_length = 256;  // bins of 3.90625 Hz: 125 and 312.5 Hz are bin centres
  const Spectrum s = WelchPsd(x, fs, settings);
  EXPECT_NEAR(BandRms(s, 100.0, 150.0), 1.5 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(BandRms(s, 250.0, 350.0), 0.2 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(BandRms(s, 0.0, 500.0), std::hypot(1.5, 0.2) / std::sqrt(2.0), 1e-9);
}

// Blocks of any size give the one-shot estimate; a segment holding a NaN is skipped and
// counted.
TEST(WelchEstimator, StreamingAndInvalidSpans) {
  const auto x = testing::GoldenTestSignal(3000, 100.0);
  WelchSettings settings;
  settings.segment_length = 200;
  const Spectrum whole = WelchPsd(x, 100.0, settings);
  WelchEstimator streamed(100.0, settings);
  for (std::size_t at = 0; at < x.size(); at += 37)
    streamed.Add(std::span(x).subspan(at, std::min<std::size_t>(37, x.size() - at)));
  const Spectrum s = streamed.Result();
  ASSERT_EQ(s.segments, whole.segments);
  for (std::size_t k = 0; k < s.density.size(); ++k)
    ASSERT_NEAR(s.density[k], whole.density[k], 1e-12 * whole.density[0]) << k;

  auto holed = x;
  holed[1000] = std::nan("");
  const Spectrum skipped = WelchPsd(holed, 100.0, settings);
  // Segments step by 100 samples: those starting at 900 and 1000 hold sample 1000.
  EXPECT_EQ(skipped.skipped, 2u);
  EXPECT_EQ(skipped.segments, whole.segments - 2);
}

TEST(WelchPsd, BadSettingsAreRefused) {
  const std::vector<double> x(1000, 1.0);
  WelchSettings settings;
  settings.overlap = settings.segment_length;
  EXPECT_THROW(WelchPsd(x, 100.0, settings), Error);
  settings = {};
  settings.segment_length = 1;
  settings.overlap = 0;
  EXPECT_THROW(WelchPsd(x, 100.0, settings), Error);
  EXPECT_THROW(WelchPsd(x, 0.0), Error);
  EXPECT_THROW(WelchPsd(std::vector<double>(100, 1.0), 100.0), Error);  // no whole segment
  const Spectrum s = WelchPsd(x, 100.0);
  EXPECT_THROW(BandRms(s, 20.0, 10.0), Error);
}

}  // namespace
}  // namespace drillkit::filters

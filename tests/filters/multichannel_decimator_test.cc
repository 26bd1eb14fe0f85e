// The decimator both series are made by: each channel as its own Decimator would make it,
// started at its first known sample, a gap fed as the last known value.
#include "filters/multichannel_decimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "filters/decimator.h"
#include "filters/iir.h"

namespace drillkit::filters {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::unique_ptr<Resampler> Tenfold() {
  return std::make_unique<Decimator>(10, ButterworthLowPass(2, 3.6, 100.0), 100.0);
}

std::vector<std::unique_ptr<Resampler>> Two() {
  std::vector<std::unique_ptr<Resampler>> r;
  r.push_back(Tenfold());
  r.push_back(Tenfold());
  return r;
}

// A constant passes exactly from the first output (the steady-state start); the columns
// taken are the ones named, in their order.
TEST(MultichannelDecimator, TakesItsColumnsAndStartsInSteadyState) {
  MultichannelDecimator decimator({2, 0}, Two());
  const std::vector<std::vector<double>> block = {std::vector<double>(200, 5.0),
                                                  std::vector<double>(200, -1.0),
                                                  std::vector<double>(200, 1500.0)};
  std::vector<std::vector<double>> out;
  decimator.ProcessBlock(block, out);
  decimator.Flush(out);
  ASSERT_EQ(out.size(), 2u);
  ASSERT_EQ(out[0].size(), 20u);
  for (const double v : out[0]) EXPECT_NEAR(v, 1500.0, 1e-9);
  for (const double v : out[1]) EXPECT_NEAR(v, 5.0, 1e-12);
}

// A gap (NaN) gives the same outputs as the channel with the gap held at its last known
// value, across blocks; a channel whose first samples are unknown starts at its first known.
TEST(MultichannelDecimator, AGapIsFedAsTheLastKnownValue) {
  std::vector<double> ramp(300), held(300);
  for (int k = 0; k < 300; ++k) ramp[k] = held[k] = 0.5 * k;
  for (int k = 120; k < 160; ++k) ramp[k] = kNaN, held[k] = held[119];
  ramp[0] = ramp[1] = kNaN;
  held[0] = held[1] = 1.0;  // the first known sample, 0.5 x 2
  MultichannelDecimator with_gap({0}, [] {
    std::vector<std::unique_ptr<Resampler>> r;
    r.push_back(Tenfold());
    return r;
  }());
  Decimator plain(10, ButterworthLowPass(2, 3.6, 100.0), 100.0);
  plain.SetSteadyState(1.0);
  std::vector<std::vector<double>> out;
  std::vector<double> expected;
  for (int start = 0; start < 300; start += 100) {
    with_gap.ProcessBlock({std::vector<double>(ramp.begin() + start, ramp.begin() + start + 100)},
                          out);
    plain.ProcessBlock(std::span<const double>(held.data() + start, 100), expected);
  }
  ASSERT_EQ(out[0].size(), expected.size());
  for (std::size_t m = 0; m < expected.size(); ++m) EXPECT_DOUBLE_EQ(out[0][m], expected[m]) << m;
}

}  // namespace
}  // namespace drillkit::filters

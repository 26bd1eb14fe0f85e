#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "acquisition/depth.h"
#include "acquisition/health.h"
#include "core/simd.h"

namespace drillkit::acquisition {
namespace {

// A head trajectory at 10 Hz with a known hole: drill 34.5 ft of travel, pull back 2 ft and
// return, finish the rod, change the rod (head up 35 ft, pause, down), drill 5 ft more.
TEST(DepthTracker, RodChangeAndPullBack) {
  RigFacts rig;
  rig.rod_length_ft = 35.0;
  rig.deck_height_ft = 3.0;
  rig.initial_rods = 1;
  DepthTracker tracker(rig, 0.0);  // no smoothing: the trajectory is exact
  double t = 0.0;
  double last_hole = -1e9;
  double last_bit = 0.0;
  const auto feed = [&](double travel) {
    const DepthSample s = tracker.Add(travel, t);
    t += 0.1;
    EXPECT_GE(s.hole_depth_ft, last_hole - 1e-12);  // never decreases
    last_hole = s.hole_depth_ft;
    last_bit = s.bit_depth_ft;
    return s;
  };
  for (double travel = 0.0; travel < 20.0; travel += 0.01) feed(travel);
  EXPECT_NEAR(last_bit, 20.0 - 3.0, 0.02);
  for (double travel = 19.9; travel > 18.0; travel -= 0.05) EXPECT_FALSE(feed(travel).on_bottom);
  EXPECT_NEAR(last_bit, 18.0 - 3.0, 0.06);  // a pull-back: the bit came up with the head
  for (double travel = 18.0; travel < 35.0; travel += 0.01) feed(travel);
  const double bottom = last_hole;
  EXPECT_NEAR(bottom, 32.0, 0.02);
  EXPECT_TRUE(tracker.rod_changes().empty());
  for (double travel = 34.9; travel > 0.0; travel -= 0.1) feed(travel);
  for (int k = 0; k < 100; ++k) feed(0.0);
  EXPECT_NEAR(last_bit, bottom, 1e-9);  // the bit rested at the bottom
  ASSERT_EQ(tracker.rod_changes().size(), 1u);
  for (double travel = 0.0; travel < 5.0; travel += 0.01) feed(travel);
  EXPECT_NEAR(last_bit, bottom + 5.0, 0.03);
  EXPECT_EQ(tracker.rod_changes()[0].rods_after, 2);
  EXPECT_NEAR(tracker.rod_changes()[0].hole_depth_ft, bottom, 1e-9);
}

TEST(DepthTracker, InitialRodsAndDeckSetTheOffset) {
  RigFacts rig;
  rig.rod_length_ft = 35.0;
  rig.deck_height_ft = 3.0;
  rig.initial_rods = 3;
  DepthTracker tracker(rig, 0.0);
  EXPECT_NEAR(tracker.Add(0.5, 0.0).bit_depth_ft, 0.5 + 70.0 - 3.0, 1e-12);
  EXPECT_EQ(tracker.Add(std::numeric_limits<double>::quiet_NaN(), 0.1).rods, 3);
}

// The mean of the last w of the values 1, 2, 3, ...: at sample n (from 1) it is
// (n + 1) / 2 until the window fills, then n - (w - 1) / 2, through many wraps of its ring.
TEST(RunningMean, IsTheBoxcarMeanThroughItsWraps) {
  constexpr std::size_t kWindow = 7;
  RunningMean mean(kWindow);
  for (std::size_t n = 1; n <= 20 * kWindow + 3; ++n) {
    const double expected = n < kWindow ? (static_cast<double>(n) + 1.0) / 2.0
                                        : static_cast<double>(n) - (kWindow - 1.0) / 2.0;
    // Sums of whole numbers are exact; the division (or product by 1 / w) rounds once.
    EXPECT_NEAR(mean.Add(static_cast<double>(n)), expected, 1e-12 * expected) << n;
  }
  EXPECT_TRUE(std::isnan(mean.Add(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_NEAR(mean.Add(20.0 * kWindow + 4.0), 20.0 * kWindow + 4.0 - 3.0, 1e-12);  // NaN not added
}

// Gives `samples` samples to a tracker's block form in blocks of uneven length (1, 1 + step,
// 1 + 2 step, ...) and expects each sample's depth to be exactly what `add(k)` gives sample
// by sample. block(first, length, out) adds samples [first, first + length).
template <typename AddBlock, typename Add>
void ExpectBlocksGiveWhatAddGives(std::size_t samples, std::size_t step, AddBlock block, Add add) {
  std::vector<double> bit(samples);
  std::vector<double> hole(samples);
  std::vector<bool> on_bottom;
  for (std::size_t first = 0, length = 1; first < samples; first += length, length += step) {
    length = std::min(length, samples - first);
    on_bottom.resize(length);
    block(first, length,
          DepthColumns{std::span(bit).subspan(first, length),
                       std::span(hole).subspan(first, length), &on_bottom});
    for (std::size_t k = first; k < first + length; ++k) {
      const DepthSample d = add(k);
      ASSERT_EQ(d.bit_depth_ft, bit[k]) << k;
      ASSERT_EQ(d.hole_depth_ft, hole[k]) << k;
      ASSERT_EQ(d.on_bottom, on_bottom[k - first]) << k;
    }
  }
}

// A head trajectory at 100 Hz (smoothed over 50 samples) through a pull-back, a gap and a
// rod change: the block form gives each sample what Add gives it, and the same rod change.
TEST(DepthTracker, BlocksGiveWhatAddGivesSampleBySample) {
  RigFacts rig;
  rig.rod_length_ft = 35.0;
  std::vector<double> travel;
  for (double x = 0.0; x < 20.0; x += 0.01) travel.push_back(x);
  for (double x = 20.0; x > 18.0; x -= 0.05) travel.push_back(x);
  for (int k = 0; k < 30; ++k) travel.push_back(std::numeric_limits<double>::quiet_NaN());
  for (double x = 18.0; x < 35.0; x += 0.01) travel.push_back(x);
  for (double x = 34.9; x > 0.0; x -= 0.1) travel.push_back(x);
  for (double x = 0.0; x < 5.0; x += 0.01) travel.push_back(x);
  std::vector<double> index(travel.size());
  for (std::size_t k = 0; k < index.size(); ++k) index[k] = 0.01 * static_cast<double>(k);
  DepthTracker one(rig, 100.0);
  DepthTracker blocks(rig, 100.0);
  ExpectBlocksGiveWhatAddGives(
      travel.size(), 37,
      [&](std::size_t first, std::size_t length, const DepthColumns& out) {
        blocks.AddBlock(std::span(travel).subspan(first, length),
                        std::span(index).subspan(first, length), out);
      },
      [&](std::size_t k) { return one.Add(travel[k], index[k]); });
  ASSERT_EQ(blocks.rod_changes().size(), 1u);
  EXPECT_EQ(one.rod_changes().size(), 1u);
  EXPECT_EQ(blocks.rod_changes()[0].end_s, one.rod_changes()[0].end_s);
}

// The same of a logger's depth (with and without a rotary speed) and of a penetration rate.
TEST(LoggedDepthTracker, BlocksGiveWhatAddGivesSampleBySample) {
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> value;
  std::vector<double> rpm;
  for (int k = 0; k < 3000; ++k) {
    value.push_back(k % 700 == 0 ? kUnknown : 0.001 * k - 0.4 * std::sin(0.01 * k));
    rpm.push_back(k % 500 < 100 ? 0.0 : 60.0);
  }
  std::vector<double> index(value.size());
  for (std::size_t k = 0; k < index.size(); ++k) index[k] = 0.01 * static_cast<double>(k);
  for (const DepthSource source : {DepthSource::kLoggedDepth, DepthSource::kPenetrationRate}) {
    for (const bool with_rpm : {true, false}) {
      LoggedDepthTracker one(source, 100.0);
      LoggedDepthTracker blocks(source, 100.0);
      ExpectBlocksGiveWhatAddGives(
          value.size(), 53,
          [&](std::size_t first, std::size_t length, const DepthColumns& out) {
            blocks.AddBlock(
                std::span(value).subspan(first, length), std::span(index).subspan(first, length),
                with_rpm ? std::span(rpm).subspan(first, length) : std::span<double>(), out);
          },
          [&](std::size_t k) { return one.Add(value[k], index[k], with_rpm ? rpm[k] : kUnknown); });
    }
  }
}

// A logger's bit depth at 1 Hz: down 1 ft in 10 s, lifted 0.5 ft and lowered again, then a
// sampler driven 1 ft below the bit without rotation, which the auger then drills through.
TEST(LoggedDepthTracker, PullBacksToldAndOnlyATurningBitDeepensTheHole) {
  LoggedDepthTracker tracker(DepthSource::kLoggedDepth, 1.0);  // 1 Hz: no smoothing
  double t = 0.0;
  const auto add = [&](double depth_ft, double rpm) { return tracker.Add(depth_ft, t++, rpm); };
  for (int k = 0; k <= 10; ++k) {
    const DepthSample s = add(0.1 * k, 60.0);
    EXPECT_TRUE(s.on_bottom) << k;
    EXPECT_NEAR(s.hole_depth_ft, 0.1 * k, 1e-12);
  }
  const DepthSample lifted = add(0.5, 60.0);
  EXPECT_FALSE(lifted.on_bottom);
  EXPECT_NEAR(lifted.bit_depth_ft, 0.5, 1e-12);
  EXPECT_NEAR(lifted.hole_depth_ft, 1.0, 1e-12);
  EXPECT_TRUE(add(0.97, 60.0).on_bottom);    // within the 0.05 ft tolerance
  const DepthSample pushed = add(2.0, 0.0);  // the sampler, not turning
  EXPECT_NEAR(pushed.hole_depth_ft, 1.0, 1e-12);
  EXPECT_NEAR(add(1.5, 60.0).hole_depth_ft, 1.5, 1e-12);  // drilled through with rotation
  // Unknown speed (no rotary speed channel) does not stop the hole deepening.
  EXPECT_NEAR(add(2.5, std::numeric_limits<double>::quiet_NaN()).hole_depth_ft, 2.5, 1e-12);
}

// 36 ft/hr for 100 s is exactly 1 ft; a zero rate is off bottom and adds nothing.
TEST(LoggedDepthTracker, PenetrationRateIntegratedOverTime) {
  LoggedDepthTracker tracker(DepthSource::kPenetrationRate, 1.0);
  DepthSample s;
  for (int k = 0; k <= 100; ++k) s = tracker.Add(36.0, k, 60.0);
  EXPECT_NEAR(s.hole_depth_ft, 1.0, 1e-12);
  EXPECT_TRUE(s.on_bottom);
  s = tracker.Add(0.0, 101.0, 60.0);
  EXPECT_FALSE(s.on_bottom);
  EXPECT_NEAR(s.hole_depth_ft, 1.0, 1e-12);
  s = tracker.Add(72.0, 111.0, 60.0);  // 10 s at 72 ft/hr: 0.2 ft
  EXPECT_NEAR(s.hole_depth_ft, 1.2, 1e-12);
}

TEST(ChannelHealth, FlatNonFiniteClippedAndSpikes) {
  ChannelHealth health;
  double t = 0.0;
  int k = 0;
  const auto add = [&](double v, double normalised = 0.1) {
    health.Add(v, normalised, t);
    t += 0.1;
    ++k;
  };
  for (int i = 0; i < 100; ++i) add(std::sin(0.3 * i));  // 0-9.9 s: fine
  add(std::sin(0.3 * 100) + 50.0);                       // a spike at 10 s
  for (int i = 101; i < 200; ++i) add(std::sin(0.3 * i));
  add(std::numeric_limits<double>::quiet_NaN());  // non-finite at 20 s
  for (int i = 0; i < 100; ++i) add(0.25);        // 20.1-30 s: flat
  for (int i = 0; i < 5; ++i) add(0.9, 1.0);      // clipped
  std::vector<Problem> found;
  for (const auto& span : health.spans()) found.push_back(span.problem);
  ASSERT_EQ(found.size(), 4u);
  EXPECT_EQ(found[0], Problem::kSpike);
  EXPECT_NEAR(health.spans()[0].start_s, 10.0, 1e-9);
  EXPECT_EQ(found[1], Problem::kNonFinite);
  EXPECT_EQ(found[2], Problem::kFlat);
  EXPECT_NEAR(health.spans()[2].start_s, 20.1, 1e-9);
  EXPECT_NEAR(health.spans()[2].end_s, 30.0, 1e-9);
  EXPECT_EQ(found[3], Problem::kClipped);
  EXPECT_TRUE(health.IsInvalid(100));
  EXPECT_FALSE(health.IsInvalid(50));
}

// A quiet channel toggling by one A/D step is not spiking, however small its typical jump.
TEST(ChannelHealth, OneStepTogglesAreNotSpikes) {
  ChannelHealth health;
  const double step = 0.02;
  for (int i = 0; i < 5000; ++i) {
    const bool toggle = i % 97 == 0;  // out one step for one sample, now and then
    health.Add(10.0 + (toggle ? step : 0.0), 0.1, 0.001 * i);
  }
  EXPECT_TRUE(health.spans().empty());
  health.Add(10.0 + 40 * step, 0.1, 5.0);  // a real spike: 40 steps out and back
  health.Add(10.0, 0.1, 5.001);
  ASSERT_EQ(health.spans().size(), 1u);
  EXPECT_EQ(health.spans()[0].problem, Problem::kSpike);
}

// AddBlock (its vector chunks on every target this CPU runs, its scalar loop between them)
// finds exactly the spans that Add finds sample by sample, over a 1 kHz channel that has all
// of it: A/D steps that repeat, noise, spikes, a gap, clipping, a transducer that dies flat
// and comes back, a hold shorter than flat_min_s, and blocks of awkward sizes. The chunks'
// typical jump is the recurrence's closed form, equal to it to rounding; no jump here lies
// within rounding of a spike limit, so the spans are equal exactly.
TEST(ChannelHealth, BlocksFindTheSpansSampleBySampleFindsOnEveryTarget) {
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 3.0);
  const double step = 0.5;  // the A/D step: the channel is quantised, so jumps of 0 abound
  std::vector<double> values, normalised, index;
  for (int i = 0; i < 60000; ++i) {
    const double t = 0.001 * i;
    double v = 800.0 + 200.0 * std::sin(0.7 * t) + noise(random);
    if (i % 4999 == 17) v += 400.0;                                             // spikes
    if (i >= 20000 && i < 27000) v = 612.0;                                     // dead for 7 s
    if (i >= 31000 && i < 34000) v = 700.0;                                     // held for 3 s
    if (i >= 40000 && i < 40003) v = std::numeric_limits<double>::quiet_NaN();  // a gap
    values.push_back(std::round(v / step) * step);
    normalised.push_back(i >= 50000 && i < 50040 ? 1.0 : values.back() / 4000.0);  // clipped
    index.push_back(t);
  }
  ChannelHealth one_by_one;
  for (std::size_t k = 0; k < values.size(); ++k)
    one_by_one.Add(values[k], normalised[k], index[k]);
  ASSERT_GE(one_by_one.spans().size(), 10u);
  for (const SimdTarget target : SupportedSimdTargets()) {
    SCOPED_TRACE(std::string(SimdTargetName(target)));
    ChannelHealth blocks(HealthSettings{}, true, target);
    for (std::size_t at = 0, size = 1; at < values.size(); at += size, size = size * 3 % 4093 + 1) {
      size = std::min(size, values.size() - at);
      blocks.AddBlock(std::span(values).subspan(at, size), std::span(normalised).subspan(at, size),
                      std::span(index).subspan(at, size));
    }
    ASSERT_EQ(blocks.spans().size(), one_by_one.spans().size());
    for (std::size_t s = 0; s < blocks.spans().size(); ++s) {
      const InvalidSpan& a = blocks.spans()[s];
      const InvalidSpan& b = one_by_one.spans()[s];
      EXPECT_EQ(a.problem, b.problem) << s;
      EXPECT_EQ(a.first_sample, b.first_sample) << s;
      EXPECT_EQ(a.last_sample, b.last_sample) << s;
      EXPECT_EQ(a.start_s, b.start_s) << s;
      EXPECT_EQ(a.end_s, b.end_s) << s;
    }
  }
}

TEST(ChannelHealth, SetPointsAreNotFlat) {
  ChannelHealth health(HealthSettings{}, false);
  for (int i = 0; i < 1000; ++i) health.Add(60.0, 0.1, 0.1 * i);
  EXPECT_TRUE(health.spans().empty());
}

}  // namespace
}  // namespace drillkit::acquisition

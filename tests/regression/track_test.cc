// Tracking K across a bit's holes: the Kalman filter against its closed form, and the wear
// alarm's detection and false-alarm rates on seeded sequences whose generating model is known
// (docs/recognition.md, "Tracking K").
#include "regression/track.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace drillkit::regression {
namespace {

// With no process noise the filter is the running mean of equally weighted estimates, and its
// variance the mean's: r / n.
TEST(TrackLnK, WithoutProcessNoiseTheLevelIsTheRunningMean) {
  TrackSettings s;
  s.process_sd_ln = 1e-12;
  s.hole_sd_ln = 0.0;
  const std::vector<HoleLnK> holes = {{"a", 1.0, 0.1, 5}, {"b", 2.0, 0.1, 5}, {"c", 4.5, 0.1, 5}};
  const std::vector<TrackPoint> t = TrackLnK(holes, s);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[0].level, 1.0, 1e-9);
  EXPECT_NEAR(t[1].level, 1.5, 1e-9);
  EXPECT_NEAR(t[2].level, 2.5, 1e-9);
  EXPECT_NEAR(t[2].level_sd, 0.1 / std::sqrt(3.0), 1e-9);
  // The third innovation: 4.5 - 1.5 over sqrt(0.01 / 2 + 0.01).
  EXPECT_NEAR(t[2].z, 3.0 / std::sqrt(0.015), 1e-6);
}

TEST(TrackLnK, EstimatesAHolesLnKWithTheExponentsHeld) {
  const model::PenetrationRateLaw law{0.5, 0.5, 0.6, {}};
  std::vector<Observation> rows(3);
  const double factors[] = {0.98, 1.0, 1.02};
  for (int i = 0; i < 3; ++i) {
    rows[i].rock = "shale";
    rows[i].w = 800.0 + 200.0 * i;
    rows[i].rpm = 60.0 + 10.0 * i;
    rows[i].rate_ft_per_hr = factors[i] * law.RateFtPerHr(rows[i].w, rows[i].rpm);
  }
  const auto e = EstimateHoleLnK("h1", rows, "shale", law, 3);
  ASSERT_TRUE(e.has_value());
  const double mean = (std::log(0.98) + std::log(1.02)) / 3.0 + std::log(0.5);
  EXPECT_NEAR(e->ln_k, mean, 1e-12);
  EXPECT_EQ(e->observations, 3);
  EXPECT_FALSE(EstimateHoleLnK("h1", rows, "shale", law, 4).has_value());
  EXPECT_FALSE(EstimateHoleLnK("h1", rows, "sandstone", law, 2).has_value());
}

// A bit's holes as the generating model has them: each hole's ln K about the bit's level by
// hole_sd (0.02), estimated with a standard error of 0.01; from `onset` on, K falls `wear` a
// hole.
std::vector<HoleLnK> Sequence(std::uint64_t seed, int holes, int onset, double wear) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<HoleLnK> out;
  for (int h = 0; h < holes; ++h) {
    const double worn = h >= onset ? (h - onset + 1) * std::log(1.0 - wear) : 0.0;
    out.push_back({"h" + std::to_string(h),
                   std::log(0.3) + worn + 0.02 * unit(random) + 0.01 * unit(random), 0.01, 8});
  }
  return out;
}

struct Rates {
  double detected_within_10 = 0.0;  // of worn sequences, alarmed within 10 holes of the onset
  double early = 0.0;               // of worn sequences, alarmed before the onset
  double false_alarm = 0.0;         // of unworn 1000-hole sequences, alarmed at all
};

Rates Measure(std::uint64_t first_seed, int sequences) {
  const TrackSettings s;
  Rates r;
  const int onset = 20;
  for (int q = 0; q < sequences; ++q) {
    const auto seed = first_seed + static_cast<std::uint64_t>(q);
    const std::vector<TrackPoint> worn = TrackLnK(Sequence(seed, onset + 40, onset, 0.01), s);
    for (int h = 0; h < static_cast<int>(worn.size()); ++h) {
      if (!worn[static_cast<std::size_t>(h)].alarm) continue;
      if (h < onset) {
        r.early += 1.0 / sequences;
      } else if (h - onset + 1 <= 10) {
        r.detected_within_10 += 1.0 / sequences;
      }
      break;
    }
    const std::vector<TrackPoint> steady = TrackLnK(Sequence(seed + 1000000, 1000, 1000, 0.0), s);
    for (const TrackPoint& p : steady) {
      if (p.alarm) {
        r.false_alarm += 1.0 / sequences;
        break;
      }
    }
  }
  return r;
}

// The CUSUM's k 0.75 and h 6 were chosen on seeds 1-1000 from a grid of k 0.25-0.75 and
// h 6-10 (there: 99.6 % detected within 10 holes, no false alarm); these bars are held on
// seeds 5001-6000, which the choice never saw (measured: 99.5 %, 0.1 %).
TEST(TrackLnK, DetectsOnePercentWearWithinTenHolesAndRarelyAlarmsWithout) {
  const Rates tuned = Measure(1, 1000);
  const Rates held_out = Measure(5001, 1000);
  std::printf(
      "seeds 1-1000: %.1f %% within 10 holes, %.1f %% early, %.1f %% false alarms\n"
      "seeds 5001-6000: %.1f %% within 10 holes, %.1f %% early, %.1f %% false alarms\n",
      100 * tuned.detected_within_10, 100 * tuned.early, 100 * tuned.false_alarm,
      100 * held_out.detected_within_10, 100 * held_out.early, 100 * held_out.false_alarm);
  EXPECT_GE(held_out.detected_within_10, 0.95);
  EXPECT_LE(held_out.false_alarm, 0.01);
  EXPECT_LE(held_out.early, 0.01);
}

}  // namespace
}  // namespace drillkit::regression

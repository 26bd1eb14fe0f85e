// The stages inspect and spectrum run, held to the sample logs' truth files and to
// Parseval's theorem.
#include <gtest/gtest.h>

#include <cmath>

#include "acquisition/channel_map.h"
#include "acquisition/recording.h"
#include "core/json_reader.h"
#include "pipeline/inspect.h"
#include "pipeline/spectra.h"
#include "tests/test_support.h"

namespace drillkit::pipeline {
namespace {

using testing::SourcePath;

// The feed-steps log's truth: 3 rod changes at known hole depths, the bailing-air transducer
// dead from 1500 s (section 4.2), 100 Hz for its duration.
TEST(SummarizeRecording, TheSampleLogAgreesWithItsTruth) {
  const std::string log = SourcePath("samples/logs/feed-steps-five-rocks.flac");
  const nlohmann::json truth =
      ReadJsonFile(SourcePath("samples/logs/feed-steps-five-rocks.truth.json"));
  const RecordingSummary s = SummarizeRecording(log, "");
  EXPECT_EQ(s.info.sample_rate_hz, truth["sample_rate_hz"].get<double>());
  EXPECT_NEAR(static_cast<double>(s.samples) / s.info.sample_rate_hz,
              truth["duration_s"].get<double>(), 0.02);
  ASSERT_EQ(s.rod_changes.size(), truth["rod_changes"].size());
  for (std::size_t i = 0; i < s.rod_changes.size(); ++i) {
    // The head position's ripple and the 0.05 ft pick-up bound where a change is seen.
    EXPECT_NEAR(s.rod_changes[i].hole_depth_ft,
                truth["rod_changes"][i]["hole_depth_ft"].get<double>(), 0.1);
    EXPECT_EQ(s.rod_changes[i].rods_after, truth["rod_changes"][i]["rods_after"].get<int>());
  }
  bool dead_found = false;
  for (const ChannelSummary& c : s.channels) {
    if (c.channel.quantity != acquisition::Quantity::kBailingAirPressure) continue;
    ASSERT_FALSE(c.invalid.empty());
    // A flat channel is judged dead after flat_min_s (5 s) of no change.
    EXPECT_NEAR(c.invalid.front().start_s, 1500.0, 6.0);
    dead_found = true;
  }
  EXPECT_TRUE(dead_found);
  EXPECT_NEAR(s.hole_depth_ft.high, truth["end_depth_ft"].get<double>(), 0.1);
}

// Parseval: the Welch density integrated over frequency is the channel's variance (the
// segments' means removed, the Hann window's power normalised): within 10 % for a noise
// channel averaged over about 200 segments.
TEST(Spectra, TheDensityIntegratesToTheVariance) {
  const std::string log = SourcePath("samples/logs/actuator-steps.flac");
  const LogSpectra spectra = Spectra({log, "", {"vibration_axial"}, 1.0, 0.5});
  ASSERT_EQ(spectra.channels.size(), 1u);
  const filters::Spectrum& psd = spectra.channels[0].spectrum;
  double power = 0.0;
  for (const double d : psd.density) power += d * psd.resolution_hz;
  const std::string map = acquisition::ResolveChannelMap(log, "");
  acquisition::RecordingReader reader(log, acquisition::ReadChannelMap(map), map);
  const std::size_t axial = *reader.ChannelOf(acquisition::Quantity::kVibrationAxial);
  double sum = 0.0, squares = 0.0;
  long n = 0;
  acquisition::Block block;
  while (reader.Next(block)) {
    for (const double v : block.channels[axial]) sum += v, squares += v * v, ++n;
  }
  const double variance = squares / n - (sum / n) * (sum / n);
  EXPECT_GT(psd.segments, 150u);
  EXPECT_NEAR(power, variance, 0.1 * variance);
}

}  // namespace
}  // namespace drillkit::pipeline

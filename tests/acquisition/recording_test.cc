#include "acquisition/recording.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "acquisition/field_layout.h"
#include "acquisition/instrument.h"
#include "acquisition/recording_writer.h"
#include "acquisition/sources.h"
#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit::acquisition {
namespace {

using ::testing::HasSubstr;

// A two-channel map: channel 0 feed chamber pressure 500 psi/V less the 200 psi retention,
// channel 1 rotary speed through the 78-tooth pick-up at 100 Hz/V. Full scale 10 V.
ChannelMap TwoChannelMap(double rate_hz) {
  ChannelMap map;
  map.sample_rate_hz = rate_hz;
  map.channel_count = 2;
  map.full_scale_volts = 10.0;
  ChannelSpec feed;
  feed.index = 0;
  feed.quantity = Quantity::kFeedPressure;
  feed.name = "W";
  feed.unit = "psi";
  feed.calibration.gain = 500.0;
  feed.minus_retention = true;
  ChannelSpec speed;
  speed.index = 1;
  speed.quantity = Quantity::kRotarySpeed;
  speed.name = "N";
  speed.unit = "rpm";
  speed.calibration.kind = Calibration::Kind::kPulse;
  speed.calibration.hz_per_volt = 100.0;
  speed.calibration.pulses_per_rev = 78.0;
  map.channels = {feed, speed};
  return map;
}

// Writes `frames` frames of a known signal: channel 0 a 0.5 Hz sine around 0.3, channel 1 a
// ramp from -0.5 to 0.5 (normalised samples).
void WriteSignal(const std::string& path, int frames, double rate_hz) {
  RecordingWriter writer(path, 2, rate_hz);
  std::vector<double> data;
  for (int k = 0; k < frames; ++k) {
    data.push_back(0.3 + 0.2 * std::sin(2.0 * std::numbers::pi * 0.5 * k / rate_hz));
    data.push_back(-0.5 + static_cast<double>(k) / frames);
  }
  writer.Write(data);
  writer.Close();
}

class FormatRoundTrip : public ::testing::TestWithParam<std::string> {};

// Every container reads back what was written, to 16-bit quantisation: 1/32768 of 10 V is
// 0.153 psi on the 500 psi/V feed channel and 0.0024 rev/min on the speed channel.
TEST_P(FormatRoundTrip, CalibratedValuesMatchTheSignal) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / ("rec" + GetParam())).string();
  const double rate = 200.0;
  WriteSignal(path, 1000, rate);
  const ChannelMap map = TwoChannelMap(rate);
  RecordingReader reader(path, map, "map.json");
  EXPECT_EQ(reader.info().channels, 2);
  EXPECT_EQ(reader.info().frames, 1000);
  Block block;
  std::int64_t k = 0;
  double worst_feed = 0.0, worst_speed = 0.0;
  while (reader.Next(block, 333)) {
    for (std::size_t i = 0; i < block.index.size(); ++i, ++k) {
      const double sine = 0.3 + 0.2 * std::sin(2.0 * std::numbers::pi * 0.5 * k / rate);
      const double ramp = -0.5 + static_cast<double>(k) / 1000.0;
      EXPECT_EQ(block.index[i], static_cast<double>(k) / rate);  // the frame's time exactly
      worst_feed =
          std::max(worst_feed, std::abs(block.channels[0][i] - (sine * 10.0 * 500.0 - 200.0)));
      worst_speed =
          std::max(worst_speed, std::abs(block.channels[1][i] - ramp * 10.0 * 100.0 * 60.0 / 78.0));
    }
  }
  EXPECT_EQ(k, 1000);
  EXPECT_LE(worst_feed, 10.0 * 500.0 / 32768.0);
  EXPECT_LE(worst_speed, 10.0 * 6000.0 / 78.0 / 32768.0);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"rec" + GetParam()});
}

INSTANTIATE_TEST_SUITE_P(Containers,
                         FormatRoundTrip,
                         ::testing::Values(".flac", ".wav", ".w64", ".rf64", ".caf"));

// Three channels of every 16-bit count (and a 24-bit file), written by libsndfile. ReadRaw
// hands a 16-bit file's counts to the reader's thread that calibrates them: each count times
// value_per_count must be the very double libsndfile's own sf_readf_double gives for it,
// normalised or in counts, WAV and FLAC; a 24-bit file comes as doubles.
TEST(SoundFileSource, SixteenBitCountsAreLibsndfilesDoublesExactly) {
  const testing::TempDir dir;
  constexpr int kChannels = 3;
  constexpr sf_count_t kFrames = 65536;
  std::vector<int> samples(kFrames * kChannels);
  for (sf_count_t k = 0; k < kFrames; ++k) {
    for (int c = 0; c < kChannels; ++c) {
      samples[static_cast<std::size_t>(k * kChannels + c)] =
          static_cast<int>((k * (2 * c + 1) + c * 7919) % 65536 - 32768) * 65536;  // 16 bits up
    }
  }
  for (const int format : {SF_FORMAT_WAV | SF_FORMAT_PCM_16, SF_FORMAT_FLAC | SF_FORMAT_PCM_16,
                           SF_FORMAT_WAV | SF_FORMAT_PCM_24}) {
    const std::string path = (dir.path() / ("counts." + std::to_string(format) +
                                            ((format & SF_FORMAT_FLAC) ? ".flac" : ".wav")))
                                 .string();
    SF_INFO info{};
    info.samplerate = 1000;
    info.channels = kChannels;
    info.format = format;
    SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
    ASSERT_NE(file, nullptr) << sf_strerror(nullptr);
    ASSERT_EQ(sf_writef_int(file, samples.data(), kFrames), kFrames);
    sf_close(file);
    const bool sixteen = (format & SF_FORMAT_SUBMASK) == SF_FORMAT_PCM_16;
    for (const bool counts : {false, true}) {
      const auto doubles = OpenSoundFile(path, counts);
      const auto raw_source = OpenSoundFile(path, counts);
      std::vector<double> values, index;
      RawFrames raw;
      std::size_t frames = 0;
      while (const std::size_t got = doubles->Read(5000, values, index)) {
        ASSERT_EQ(raw_source->ReadRaw(5000, raw), got);
        ASSERT_EQ(raw.counts.empty(), !sixteen);
        ASSERT_EQ(raw.index, index);
        for (std::size_t i = 0; i < values.size(); ++i) {
          const double from_raw = sixteen ? raw.counts[i] * raw.value_per_count : raw.values[i];
          ASSERT_EQ(std::bit_cast<std::uint64_t>(from_raw), std::bit_cast<std::uint64_t>(values[i]))
              << path << " counts " << counts << " sample " << i;
        }
        frames += got;
      }
      EXPECT_EQ(frames, static_cast<std::size_t>(kFrames));
    }
  }
}

TEST(RecordingReader, BlockSizeDoesNotChangeTheValues) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "rec.w64").string();
  WriteSignal(path, 5000, 1000.0);
  const auto read_all = [&](std::size_t block_frames) {
    RecordingReader reader(path, TwoChannelMap(1000.0), "map.json");
    std::vector<double> values;
    Block block;
    while (reader.Next(block, block_frames)) {
      values.insert(values.end(), block.channels[0].begin(), block.channels[0].end());
    }
    return values;
  };
  EXPECT_EQ(read_all(1), read_all(4096));
  EXPECT_EQ(read_all(7).size(), 5000u);
}

TEST(RecordingReader, HealthOffGivesTheSameValuesAndNoSpans) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "rec.caf").string();
  WriteSignal(path, 3000, 100.0);
  ReaderOptions quiet;
  quiet.watch_health = false;
  RecordingReader watched(path, TwoChannelMap(100.0), "map.json");
  RecordingReader unwatched(path, TwoChannelMap(100.0), "map.json", {}, "test", quiet);
  Block a, b;
  while (watched.Next(a)) {
    ASSERT_TRUE(unwatched.Next(b));
    EXPECT_EQ(a.channels, b.channels);
  }
  EXPECT_TRUE(unwatched.health()[0].spans().empty());
}

TEST(RecordingReader, MapThatDisagreesWithTheFile) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "rec.wav").string();
  WriteSignal(path, 100, 200.0);
  ChannelMap map = TwoChannelMap(200.0);
  map.channel_count = 3;
  EXPECT_THAT([&] { RecordingReader(path, map, "m.json"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("m.json: channel_count: expected 2 channels")));
  map = TwoChannelMap(100.0);
  EXPECT_THAT(
      [&] { RecordingReader(path, map, "m.json"); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("m.json: sample_rate_hz: expected 200")));
  map = TwoChannelMap(200.0);
  map.channels[1].index = 5;
  EXPECT_THAT([&] { RecordingReader(path, map, "m.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "m.json: channels[1].index: expected an index below the recording's 2")));
  map = TwoChannelMap(200.0);
  EXPECT_THAT([&] { RecordingReader(path, map, "m.json", {Quantity::kHeadPosition}, "depth"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("expected a head_position channel, which depth needs")));
}

TEST(RecordingReader, TruncatedAndCorruptFiles) {
  const testing::TempDir dir;
  const std::string wav = (dir.path() / "rec.wav").string();
  WriteSignal(wav, 2000, 200.0);
  std::filesystem::resize_file(wav, std::filesystem::file_size(wav) - 3001);
  EXPECT_THAT([&] { RecordingReader(wav, TwoChannelMap(200.0), "m.json"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr(wav + ": header: the recording is truncated or corrupt")));
  // FLAC declares its frame count; a cut stream fails where the frames run out.
  const std::string flac = (dir.path() / "rec.flac").string();
  WriteSignal(flac, 20000, 200.0);
  std::filesystem::resize_file(flac, std::filesystem::file_size(flac) / 2);
  {
    RecordingReader reader(flac, TwoChannelMap(200.0), "m.json");
    Block block;
    EXPECT_THAT(
        [&] {
          while (reader.Next(block)) {
          }
        },
        ::testing::ThrowsMessage<InputError>(HasSubstr("truncated or corrupt")));
  }
  const std::string junk = dir.Write("junk.flac", std::string(5000, 'x'));
  EXPECT_THAT(
      [&] { RecordingReader(junk, TwoChannelMap(200.0), "m.json"); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("expected a recording libsndfile reads")));
  EXPECT_THAT(
      [&] { RecordingReader((dir.path() / "none.wav").string(), TwoChannelMap(200.0), "m"); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("cannot open the file")));
}

TEST(RecordingWriter, FlacRefusesMoreThanEightChannelsAndLeavesNothing) {
  const testing::TempDir dir;
  EXPECT_THAT([&] { RecordingWriter((dir.path() / "x.flac").string(), 16, 1000.0); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("FLAC holds at most 8 channels")));
  {
    RecordingWriter abandoned((dir.path() / "y.w64").string(), 2, 100.0);
    const std::vector<double> frame = {0.1, 0.2};
    abandoned.Write(frame);
  }
  EXPECT_TRUE(dir.Entries().empty());
}

// The instrument and the reader are inverses up to the 12-bit A/D: 20 V / 4096 = 4.9 mV,
// 2.4 psi on the 500 psi/V feed channel.
TEST(Instrument, QuantisesTo12BitsAndReadsBack) {
  const testing::TempDir dir;
  const ChannelMap map = TwoChannelMap(100.0);
  InstrumentSettings settings;
  settings.feed_psi = 0.0;
  settings.rpm = 0.0;
  Instrument instrument(map, 2, settings);
  const std::string path = (dir.path() / "i.flac").string();
  {
    RecordingWriter writer(path, 2, 100.0);
    std::vector<double> frame(2);
    const bool frozen[2] = {false, false};
    for (int k = 0; k < 300; ++k) {
      const double physical[2] = {1000.0 + k, 60.0 + 0.1 * k};
      instrument.Record(physical, frozen, frame);
      writer.Write(frame);
    }
    writer.Close();
  }
  RecordingReader reader(path, map, "m.json");
  Block block;
  ASSERT_TRUE(reader.Next(block, 1000));
  for (int k = 0; k < 300; ++k) {
    EXPECT_NEAR(block.channels[0][k], 1000.0 + k, 0.5 * 20.0 / 4096.0 * 500.0 + 1e-9);
    EXPECT_NEAR(block.channels[1][k], 60.0 + 0.1 * k, 0.5 * 20.0 / 4096.0 * 6000.0 / 78.0 + 1e-9);
  }
}

}  // namespace
}  // namespace drillkit::acquisition

// drillkit synth writes a recording whose truth file says exactly what the plant did; read
// back through its channel map, the recording must agree with the truth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>

#include "acquisition/recording.h"
#include "core/json_reader.h"
#include "tests/test_support.h"

namespace drillkit::acquisition {
namespace {

using ::testing::HasSubstr;

constexpr const char* kProtocol = R"({
  "schema": "drillkit.protocol/1",
  "name": "test",
  "sample_rate_hz": 100,
  "start_depth_ft": 30.5,
  "drilling": {"feed_psi": 1500, "rpm": 90},
  "bailing_air_dies_at_s": 60,
  "tests": [
    {"kind": "feed_steps", "rock": "bankston_fork_limestone", "rpm": 80, "steps": [1500, 2000], "state_s": 20},
    {"kind": "rotary_steps_in_air", "steps": [40, 70], "state_s": 8},
    {"kind": "speed_steps", "feed_psi": 2500, "steps": [100, 125], "state_s": 20}
  ]
})";

struct Synthesised {
  testing::TempDir dir;
  std::string recording;
  nlohmann::json truth;
};

// Fills `s` (a TempDir cannot move, so the caller owns it).
void Make(Synthesised& s) {
  const std::string protocol = s.dir.Write("p.json", kProtocol);
  s.recording = (s.dir.path() / "log.flac").string();
  const auto run = testing::RunDrillkit(
      {"synth", "--model", testing::SourcePath("samples/models/delta-mine-1990.json"), "--strata",
       testing::SourcePath("samples/strata/delta-mine-test-hole-140ft.json"), "--protocol",
       protocol, "-o", s.recording, "--seed", "7"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  s.truth = ReadJsonFile((s.dir.path() / "log.truth.json").string());
}

TEST(Synth, RecordingAgreesWithItsTruth) {
  Synthesised s;
  Make(s);
  const ChannelMap map = ReadChannelMap(SidecarMapPath(s.recording));
  RecordingReader reader(s.recording, map, SidecarMapPath(s.recording));
  const auto feed = *reader.ChannelOf(Quantity::kFeedPressure);
  const auto speed = *reader.ChannelOf(Quantity::kRotarySpeed);
  const auto rot = *reader.ChannelOf(Quantity::kRotationPressure);
  std::vector<double> time, w, n, p, hole;
  Block block;
  while (reader.Next(block)) {
    time.insert(time.end(), block.index.begin(), block.index.end());
    w.insert(w.end(), block.channels[feed].begin(), block.channels[feed].end());
    n.insert(n.end(), block.channels[speed].begin(), block.channels[speed].end());
    p.insert(p.end(), block.channels[rot].begin(), block.channels[rot].end());
    hole.insert(hole.end(), block.hole_depth_ft.begin(), block.hole_depth_ft.end());
  }
  const auto& states = s.truth["states"];
  ASSERT_EQ(states.size(), 6u);
  // The last 5 s of each state, averaged: noise (4 psi, 0.4 rev/min, 8 psi) and 12-bit
  // steps (2.4 psi, 0.4 rev/min, 2.4 psi) average down to well under these tolerances.
  for (const auto& state : states) {
    const double end = state["end_s"].get<double>();
    double sw = 0, sn = 0, sp = 0;
    int count = 0;
    for (std::size_t k = 0; k < time.size(); ++k) {
      if (time[k] > end - 5.0 && time[k] <= end - 0.01) {
        sw += w[k], sn += n[k], sp += p[k];
        ++count;
      }
    }
    ASSERT_GT(count, 400);
    EXPECT_NEAR(sw / count, state["steady"]["feed_psi"].get<double>(), 2.0);
    EXPECT_NEAR(sn / count, state["steady"]["rpm"].get<double>(), 0.3);
    EXPECT_NEAR(sp / count, state["steady"]["rot_psi"].get<double>(), 3.0);
  }
  // Hole depth rebuilt from the head position across the rod change, at each state end,
  // within 0.04 ft of the plant's depth: the 0.5 s smoothing lags by R x 0.25 s (0.016 ft
  // at the fastest state's 220 ft/hr), the 12-bit head channel has 0.02 ft steps, and what
  // is left of the 0.02 ft ripple and 0.003 ft noise after smoothing is under 0.004 ft.
  for (const auto& state : states) {
    const double end = state["end_s"].get<double>();
    const auto k = static_cast<std::size_t>(std::lround(end * 100.0)) - 2;
    EXPECT_NEAR(hole[k], state["steady"]["depth_ft"].get<double>(), 0.04) << end;
  }
  ASSERT_EQ(s.truth["rod_changes"].size(), 1u);
  ASSERT_EQ(reader.rod_changes().size(), 1u);
  EXPECT_NEAR(reader.rod_changes()[0].hole_depth_ft,
              s.truth["rod_changes"][0]["hole_depth_ft"].get<double>(), 0.04);
  // The in-air states: no rock, so P_rot is the friction line 325 + 1.8443 N.
  for (const auto& state : states) {
    if (state["bit_on_rock"].get<bool>()) continue;
    const auto& steady = state["steady"];
    EXPECT_NEAR(steady["rot_psi"].get<double>(), 325.0 + 1.8443 * steady["rpm"].get<double>(),
                1e-6);
  }
  // The bailing air channel died at 60 s: reported flat from then to the end.
  const auto bailing = *reader.ChannelOf(Quantity::kBailingAirPressure);
  bool flat = false;
  for (const auto& span : reader.health()[bailing].spans()) {
    if (span.problem == Problem::kFlat) {
      flat = true;
      EXPECT_NEAR(span.start_s, 60.0, 0.02);
      EXPECT_NEAR(span.end_s, s.truth["duration_s"].get<double>(), 0.02);
    }
  }
  EXPECT_TRUE(flat);
  EXPECT_TRUE(reader.health()[feed].spans().empty());
}

// Whatever share of the work the decoder thread takes on (none, the depth, the depth and a
// channel, everything, or the balanced default) and at any block size, a synth log reads to
// the same blocks: every channel and its health spans equal the all-on-one-thread read's,
// and the depth equals what a tracker given the calibrated depth channel sample by sample
// makes, bit for bit, with the same rod change. For a head position (the synth's log, one
// rod change) and for a logged depth (its head channel read as a bit depth).
TEST(Synth, BlocksAreTheSameAtAnyDecoderShareAndBlockSize) {
  Synthesised s;
  Make(s);
  for (const Quantity source : {Quantity::kHeadPosition, Quantity::kBitDepth}) {
    ChannelMap map = ReadChannelMap(SidecarMapPath(s.recording));
    for (ChannelSpec& spec : map.channels) {
      if (spec.quantity == Quantity::kHeadPosition) spec.quantity = source;
    }
    struct Read {
      std::vector<std::vector<double>> channels;
      std::vector<std::vector<InvalidSpan>> spans;
      std::vector<double> index, bit, hole;
      std::vector<bool> on_bottom;
      std::vector<RodChange> rod_changes;
      std::size_t depth_channel = 0, speed_channel = 0;
    };
    // Blocks of `frames` frames, or of 16384, 7, 1000 and 333 in turn where it is 0 (the
    // decoder, reading ahead at the size asked before, then gives its blocks out in parts).
    const auto read = [&](bool watch_health, std::size_t frames, int share) -> Read {
      ReaderOptions options;
      options.watch_health = watch_health;
      options.decoder_share = share;
      RecordingReader reader(s.recording, map, "map.json", {}, "test", options);
      Read out;
      out.depth_channel = *reader.depth_channel();
      out.speed_channel = *reader.ChannelOf(Quantity::kRotarySpeed);
      out.channels.resize(reader.channels().size());
      Block block;
      const auto append = [](auto& to, const auto& from) {
        to.insert(to.end(), from.begin(), from.end());
      };
      constexpr std::size_t kTurns[] = {16384, 7, 1000, 333};
      for (std::size_t call = 0;; ++call) {
        const std::size_t asked = frames > 0 ? frames : kTurns[call % 4];
        if (!reader.Next(block, asked)) break;
        EXPECT_LE(block.index.size(), asked);
        for (std::size_t c = 0; c < out.channels.size(); ++c) {
          EXPECT_EQ(block.channels[c].size(), block.index.size());
          append(out.channels[c], block.channels[c]);
        }
        append(out.index, block.index);
        append(out.bit, block.bit_depth_ft);
        append(out.hole, block.hole_depth_ft);
        append(out.on_bottom, block.on_bottom);
      }
      out.rod_changes = reader.rod_changes();
      for (const ChannelHealth& health : reader.health()) out.spans.push_back(health.spans());
      return out;
    };
    const Read reference = read(true, 16384, 0);
    const std::vector<double>& from = reference.channels[reference.depth_channel];
    const std::vector<double>& speed = reference.channels[reference.speed_channel];
    ASSERT_GT(from.size(), 10000u);
    std::size_t spans = 0;
    for (const auto& channel : reference.spans) spans += channel.size();
    ASSERT_GT(spans, 0u) << "the synth log's dead bailing-air channel at least";
    const double rate_hz = map.sample_rate_hz.value();
    DepthTracker head(map.rig, rate_hz);
    LoggedDepthTracker logged(DepthSource::kLoggedDepth, rate_hz);
    for (std::size_t k = 0; k < from.size(); ++k) {
      const DepthSample d = source == Quantity::kHeadPosition
                                ? head.Add(from[k], reference.index[k])
                                : logged.Add(from[k], reference.index[k], speed[k]);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(d.bit_depth_ft),
                std::bit_cast<std::uint64_t>(reference.bit[k]))
          << k;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(d.hole_depth_ft),
                std::bit_cast<std::uint64_t>(reference.hole[k]))
          << k;
      ASSERT_EQ(d.on_bottom, reference.on_bottom[k]) << k;
    }
    if (source == Quantity::kHeadPosition) {
      ASSERT_EQ(reference.rod_changes.size(), 1u);
      EXPECT_EQ(head.rod_changes().size(), 1u);
    }
    for (const std::size_t frames :
         {std::size_t{7}, std::size_t{1000}, std::size_t{16384}, std::size_t{0}}) {
      for (const bool watch_health : {true, false}) {
        for (const int share : {ReaderOptions::kBalanced, 0, 1, 2, 1000}) {
          const Read other = read(watch_health, frames, share);
          const std::string name =
              std::to_string(frames) + (watch_health ? " health " : " ") + std::to_string(share);
          EXPECT_EQ(other.index, reference.index) << name;
          EXPECT_EQ(other.channels, reference.channels) << name;
          ASSERT_EQ(other.spans.size(), reference.spans.size()) << name;
          for (std::size_t c = 0; c < other.spans.size(); ++c) {
            if (!watch_health) {
              EXPECT_TRUE(other.spans[c].empty()) << name << " channel " << c;
              continue;
            }
            ASSERT_EQ(other.spans[c].size(), reference.spans[c].size()) << name << " channel " << c;
            for (std::size_t k = 0; k < other.spans[c].size(); ++k) {
              const InvalidSpan& a = other.spans[c][k];
              const InvalidSpan& b = reference.spans[c][k];
              EXPECT_TRUE(a.problem == b.problem && a.first_sample == b.first_sample &&
                          a.last_sample == b.last_sample && a.start_s == b.start_s &&
                          a.end_s == b.end_s)
                  << name << " channel " << c << " span " << k;
            }
          }
          EXPECT_EQ(other.bit, reference.bit) << name;
          EXPECT_EQ(other.hole, reference.hole) << name;
          EXPECT_EQ(other.on_bottom, reference.on_bottom) << name;
          ASSERT_EQ(other.rod_changes.size(), reference.rod_changes.size()) << name;
          for (std::size_t r = 0; r < other.rod_changes.size(); ++r) {
            EXPECT_EQ(other.rod_changes[r].start_s, reference.rod_changes[r].start_s) << name;
            EXPECT_EQ(other.rod_changes[r].end_s, reference.rod_changes[r].end_s) << name;
            EXPECT_EQ(other.rod_changes[r].hole_depth_ft, reference.rod_changes[r].hole_depth_ft)
                << name;
          }
        }
      }
    }
  }
}

TEST(Synth, SeededAndDeterministic) {
  Synthesised a, b;
  Make(a);
  Make(b);
  std::ifstream fa(a.recording, std::ios::binary), fb(b.recording, std::ios::binary);
  const std::string ca((std::istreambuf_iterator<char>(fa)), {});
  const std::string cb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(ca, cb);
  EXPECT_GT(ca.size(), 10000u);
}

TEST(Synth, BadInputLeavesNothing) {
  const testing::TempDir dir;
  const std::string protocol = dir.Write(
      "p.json",
      R"({"schema": "drillkit.protocol/1", "tests": [{"kind": "feed_steps", "rpm": 60, "steps": []}]})");
  const auto run = testing::RunDrillkit(
      {"synth", "--model", testing::SourcePath("samples/models/delta-mine-1990.json"), "--strata",
       testing::SourcePath("samples/strata/chapter8-five-layers.json"), "--protocol", protocol,
       "-o", (dir.path() / "x.flac").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("p.json: tests[0].steps: expected at least one state"));
  EXPECT_EQ(testing::LineCount(run.err), 1);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"p.json"});
}

}  // namespace
}  // namespace drillkit::acquisition

#pragma once

#include <array>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "acquisition/channel_map.h"
#include "acquisition/depth.h"
#include "acquisition/health.h"
#include "acquisition/sources.h"

namespace drillkit::acquisition {

// A physical channel the reader produces, in drillkit's internal unit.
struct OutputChannel {
  std::string name;
  Quantity quantity = Quantity::kUnused;
  std::string unit;
};

// A block of calibrated samples: index[k] is the time (s from the start) or the depth (ft)
// of sample k; channels[c][k] the value of output channel c. When the reader has a depth
// source, bit_depth_ft, hole_depth_ft and on_bottom carry the rebuilt depth.
struct Block {
  std::int64_t first_sample = 0;
  std::vector<double> index;
  std::vector<std::vector<double>> channels;
  std::vector<double> bit_depth_ft;
  std::vector<double> hole_depth_ft;
  std::vector<bool> on_bottom;
};

// How a RecordingReader judges and rebuilds.
struct ReaderOptions {
  // Watch every channel's health (invalid spans). Off, the reader only calibrates and
  // rebuilds depth (`ingest_bench` times both ways).
  bool watch_health = true;
  HealthSettings health;
  DepthSettings depth;
  // How much of a sound file's work the thread that decodes it takes on beside its decode,
  // in shares: the first is the depth with the channels it is made from, each further one
  // more channel's calibration and health watch. By default (kBalanced) the share that
  // evens the two threads' time per frame, each measured as it reads; a test fixes it (more
  // than there are is all of them). The blocks and the health are the same at any share.
  static constexpr int kBalanced = -1;
  int decoder_share = kBalanced;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// A recording read through its channel map: raw frames to volts (normalised sample times
// full scale; counts and text values as they are), through each channel's calibration, to
// the quantity's internal unit (eq. 4.5's retention subtracted where the map says), the
// inlet and outlet pressures subtracted into P_rot; the hole depth rebuilt from the head
// position (or, in a time-indexed log without one, from the logger's bit depth, hole depth or
// penetration rate); every channel's health watched. Streams in blocks: memory is bounded by the
// block size whatever the recording's length.
class RecordingReader {
 public:
  // Throws drillkit::InputError when the map disagrees with the recording (channel count,
  // sample rate, an index beyond the channels, a column not in the header) naming the map
  // file, or when `require` lists a quantity the map lacks (for `task`).
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  RecordingReader(const std::string& recording_path,
                  const ChannelMap& map,
                  const std::string& map_path,
                  const std::vector<Quantity>& require = {},
                  const std::string& task = "this command",
                  const ReaderOptions& options = {});

  const SourceInfo& info() const { return source_->info(); }
  // The source's warnings so far (docs: SampleSource::warnings).
  const std::vector<std::string>& warnings() const { return source_->warnings(); }
  const ChannelMap& map() const { return map_; }
  const std::vector<OutputChannel>& channels() const { return outputs_; }
  std::optional<std::size_t> ChannelOf(Quantity quantity) const;
  // Where the blocks' bit_depth_ft, hole_depth_ft and on_bottom come from (for a
  // time-indexed recording), and the channel they are made from.
  DepthSource depth_source() const { return depth_source_; }
  bool has_depth() const { return depth_source_ != DepthSource::kNone; }
  std::optional<std::size_t> depth_channel() const;

  // The next block of up to `frames` samples; false at the end.
  bool Next(Block& block, std::size_t frames = 16384);

  // After reading, once Next has returned false: the health of each output channel (no spans
  // when not watched) and the rod changes. Until then the decoder thread may be working on
  // the blocks ahead.
  const std::vector<ChannelHealth>& health() const { return health_; }
  const std::vector<RodChange>& rod_changes() const { return depth_.rod_changes(); }
  std::int64_t samples_read() const { return samples_read_; }

 private:
  struct Input {
    int source_column = 0;
    // Linear and pulse calibrations, the unit conversion and the retention fold into
    // value = scale raw + shift; a table needs the general path.
    bool affine = true;
    double scale = 1.0;
    double shift = 0.0;
    double volts_per_raw = 1.0;       // full scale for normalised samples, 1 otherwise
    double normalised_per_raw = 0.0;  // to judge clipping; 0 when it cannot be judged
    const ChannelSpec* spec = nullptr;
    UnitConversion to_internal;
    double minus_psi = 0.0;
  };
  double Calibrate(const Input& input, double raw) const;
  // Output c's values at frames [first, first + count) of `frames` (`per_raw` times a raw
  // frame is its double) into value[0..count), and the normalised samples the health watch
  // judges clipping by into normalised[0..count) unless it is null.
  template <typename Raw>
  void CalibrateChannel(std::size_t c,
                        const std::vector<Raw>& frames,
                        double per_raw,
                        std::size_t first,
                        std::size_t count,
                        double* value,
                        double* normalised) const;
  // Outputs `channels` at raw frames [first, first + count) into columns[c][0..count), their
  // health watched (when it is), in tiles of frames that stay in the first-level cache.
  void CalibrateOutputs(const RawFrames& raw,
                        std::size_t first,
                        std::size_t count,
                        std::span<const std::size_t> channels,
                        std::vector<std::vector<double>>& columns);
  // A block's depth columns from its index and its depth channel (and the rotary speed,
  // where the depth needs it).
  void RebuildDepth(std::span<const double> index,
                    const std::vector<std::vector<double>>& columns,
                    std::vector<double>& bit_depth_ft,
                    std::vector<double>& hole_depth_ft,
                    std::vector<bool>& on_bottom);

  ChannelMap map_;
  std::unique_ptr<SampleSource> source_;
  std::vector<OutputChannel> outputs_;
  std::vector<Input> inputs_;  // one per output; rotation inlet for P_rot pairs
  std::vector<std::optional<Input>> minus_inputs_;  // the outlet subtracted, per output
  std::vector<ChannelHealth> health_;
  bool watch_health_ = true;
  DepthSource depth_source_ = DepthSource::kNone;
  int depth_channel_ = -1;  // output index of the channel the depth is made from
  int speed_channel_ = -1;  // and of the rotary speed, which a logged depth needs
  bool depth_needs_speed_ = false;
  DepthTracker depth_;
  LoggedDepthTracker logged_depth_;
  std::int64_t samples_read_ = 0;
  std::size_t gaps_marked_ = 0;

  // The work on a block in shares (ReaderOptions::decoder_share): the outputs in the order
  // the decoder thread takes them, the depth's first, and how many go with the depth.
  std::vector<std::size_t> output_order_;
  std::size_t depth_outputs_ = 0;
  std::size_t share_count_ = 0;
  std::size_t DecoderOutputs(std::size_t share) const;
  bool DecoderDepth(std::size_t share) const { return depth_outputs_ > 0 && share >= 1; }

  // A block as read, with the decoder thread's share of its work done.
  struct Decoded {
    RawFrames raw;
    std::size_t frames = 0;
    std::size_t share = 0;
    std::vector<std::vector<double>> columns;  // its outputs, where the decoder made them
    std::vector<double> bit_depth_ft;          // and its depth
    std::vector<double> hole_depth_ft;
    std::vector<bool> on_bottom;
    double decode_s = 0.0;  // the decoder's time on its read, its outputs and the depth
    double outputs_s = 0.0;
    double depth_s = 0.0;
    std::exception_ptr error;
  };
  // Sound files are decoded on a second thread (one for the reader's life: a thread per
  // block costs its stack's page faults), up to two blocks ahead of the one this thread
  // works on, so that neither waits on the other's wake-up. Block b goes in ring_[b % 3].
  // Text exports are read here, into ring_[0].
  static constexpr std::size_t kRing = 3;
  std::array<Decoded, kRing> ring_;
  std::size_t offset_ = 0;  // frames of the current block already given out
  bool at_end_ = false;
  void StartDecoder();
  void DecoderLoop();
  // The share of the work the decoder takes on from now on: where its time per frame stays
  // below this thread's, moving only where the thread it goes to stays the quicker.
  void PlaceWork();
  bool prefetch_ = false;
  std::thread decoder_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::size_t published_ = 0;  // blocks the decoder has finished
  std::size_t finished_ = 0;   // blocks this thread has given out whole
  std::size_t request_frames_ = 0;
  bool stopping_ = false;
  int fixed_share_ = ReaderOptions::kBalanced;
  std::size_t target_share_ = 0;
  // Running averages of the seconds per frame of the decode, and on each thread of one
  // output's calibration and health watch and of the depth: the same work takes longer on the
  // decoder, whose columns go to this thread's core.
  struct ThreadCosts {
    double output_s_per_frame = 0.0;
    double depth_s_per_frame = 0.0;
  };
  double decode_s_per_frame_ = 0.0;
  ThreadCosts decoder_costs_;
  ThreadCosts reader_costs_;
};

}  // namespace drillkit::acquisition

#pragma once

#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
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
  // rebuilds depth: about four times less work per sample.
  bool watch_health = true;
  HealthSettings health;
  DepthSettings depth;
  // Which thread rebuilds a sound file's depth: the one with less to do, by the time each
  // takes per frame (the default), or always the one that calibrates, or always the one that
  // decodes. The depth is the same on either.
  enum class DepthThread { kBalanced, kReader, kDecoder };
  DepthThread depth_thread = DepthThread::kBalanced;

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

  // After reading: the health of each output channel (no spans when not watched) and the
  // rod changes. Only once Next has returned false for the rod changes: until then the
  // decoder thread may be rebuilding the next block's depth.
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
  // A block's depth columns into depth_block_, from its index and its depth channel (and the
  // rotary speed, where the depth needs it).
  void RebuildDepth(std::span<const double> index,
                    std::span<const double> from,
                    std::span<const double> speed);
  // The same from `got` raw frames, the channels calibrated for it: the decoder thread's work
  // beside its decode, when the reading thread has more to do.
  void RebuildDepthFromRaw(const RawFrames& raw, std::size_t got);
  // Moves depth_block_'s columns into the block.
  void TakeDepth(Block& block);
  struct DepthBlock {
    std::vector<double> from;
    std::vector<double> speed;
    std::vector<double> bit_depth_ft;
    std::vector<double> hole_depth_ft;
    std::vector<bool> on_bottom;
  };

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
  RawFrames raw_;
  // Sound files decode the next block on a second thread while this one is processed: one
  // decoder thread for the reader's life (a thread per block costs its stack's page faults).
  void StartDecoder();
  void DecoderLoop();
  bool prefetch_ = false;
  std::thread decoder_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool requested_ = false;  // a block has been asked for and not yet taken
  bool decoded_ = false;    // it is ready in next_raw_
  bool stopping_ = false;
  std::size_t request_frames_ = 0;
  bool decoder_rebuilds_depth_ = false;  // the block asked for, and so depth_block_
  // Where the depth goes: the seconds per frame of the decode, of the calibration and health
  // watch, and of the depth, each a running average over the blocks.
  ReaderOptions::DepthThread depth_thread_ = ReaderOptions::DepthThread::kBalanced;
  void PlaceDepth();
  double decode_s_per_frame_ = 0.0;
  double work_s_per_frame_ = 0.0;
  double depth_s_per_frame_ = 0.0;
  double decoded_s_ = 0.0;  // the decoder's last block: its decode and its depth
  double decoded_depth_s_ = 0.0;
  std::size_t decoded_frames_ = 0;
  std::exception_ptr decode_error_;
  RawFrames next_raw_;
  DepthBlock depth_block_;  // the depth of raw_, or of next_raw_ once the decoder has it
};

}  // namespace drillkit::acquisition

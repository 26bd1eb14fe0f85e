#include "acquisition/recording.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.h"
#include "core/settings_check.h"

namespace drillkit::acquisition {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A running average of a block's seconds per frame: the last eight blocks, most of it.
void Average(double& per_frame, double seconds, std::size_t frames) {
  const double sample = seconds / static_cast<double>(frames);
  per_frame = per_frame == 0.0 ? sample : per_frame + 0.25 * (sample - per_frame);
}

}  // namespace

RecordingReader::RecordingReader(const std::string& recording_path,
                                 const ChannelMap& map,
                                 const std::string& map_path,
                                 const std::vector<Quantity>& require,
                                 const std::string& task,
                                 const ReaderOptions& options)
    : map_(map),
      source_((options.Validate(), OpenRecording(recording_path, map))),
      watch_health_(options.watch_health),
      depth_(map.rig, source_->info().sample_rate_hz, options.depth),
      logged_depth_(DepthSource::kNone, source_->info().sample_rate_hz) {
  for (const Quantity quantity : require) map_.Require(quantity, task, map_path);
  const SourceInfo& info = source_->info();
  const bool text =
      IsTextExport(recording_path) || IsLas(recording_path) || IsDiggs(recording_path);
  prefetch_ = !text;
  depth_thread_ = options.depth_thread;
  if (!text && map_.channel_count && *map_.channel_count != info.channels) {
    throw InputError(map_path, "channel_count",
                     "expected " + std::to_string(info.channels) + " channels as " +
                         recording_path + " has, got " + std::to_string(*map_.channel_count));
  }
  if (!text && map_.sample_rate_hz &&
      std::abs(*map_.sample_rate_hz - info.sample_rate_hz) > 1e-9 * info.sample_rate_hz) {
    throw InputError(map_path, "sample_rate_hz",
                     "expected " + std::to_string(info.sample_rate_hz) + " Hz as " +
                         recording_path + " has, got " + std::to_string(*map_.sample_rate_hz));
  }
  const auto make_input = [&](const ChannelSpec& spec, std::size_t position) {
    Input input;
    input.spec = &spec;
    if (text) {
      if (!spec.column) {
        throw InputError(map_path, "channels[" + std::to_string(position) + "]",
                         "expected a column name for a text export, got an index");
      }
      // The source reads the mapped columns in map order, unused and voice left out.
      int read_before = 0;
      for (std::size_t j = 0; j < position; ++j) {
        const ChannelSpec& other = map_.channels[j];
        if (other.column && other.quantity != Quantity::kUnused &&
            other.quantity != Quantity::kVoice) {
          ++read_before;
        }
      }
      input.source_column = read_before;
    } else {
      if (!spec.index) {
        throw InputError(map_path, "channels[" + std::to_string(position) + "]",
                         "expected a channel index for a sound file, got a column name");
      }
      if (*spec.index >= info.channels) {
        throw InputError(map_path, "channels[" + std::to_string(position) + "].index",
                         "expected an index below the recording's " +
                             std::to_string(info.channels) + " channels, got " +
                             std::to_string(*spec.index));
      }
      input.source_column = *spec.index;
      if (!map_.samples_are_counts) {
        input.volts_per_raw = spec.full_scale_volts.value_or(map_.full_scale_volts);
        input.normalised_per_raw = 1.0;
      }
    }
    input.to_internal = *ConversionToInternal(spec.quantity, spec.unit);
    if (spec.minus_retention) input.minus_psi = map_.rig.retention_pressure_psi;
    const Calibration& c = spec.calibration;
    const double f = input.to_internal.factor;
    input.affine = c.kind != Calibration::Kind::kTable;
    if (c.kind == Calibration::Kind::kLinear) {
      input.scale = f * c.gain * input.volts_per_raw;
      input.shift = f * c.offset + input.to_internal.offset - input.minus_psi;
    } else if (c.kind == Calibration::Kind::kPulse) {
      input.scale = f * 60.0 * c.hz_per_volt / c.pulses_per_rev * input.volts_per_raw;
      input.shift = input.to_internal.offset - input.minus_psi;
    }
    return input;
  };
  const ChannelSpec* outlet = map_.Find(Quantity::kRotationPressureOutlet);
  for (std::size_t i = 0; i < map_.channels.size(); ++i) {
    const ChannelSpec& spec = map_.channels[i];
    if (spec.quantity == Quantity::kUnused || spec.quantity == Quantity::kVoice ||
        spec.quantity == Quantity::kRotationPressureOutlet) {
      continue;
    }
    Input input = make_input(spec, i);
    OutputChannel out{spec.name, spec.quantity, std::string(InternalUnit(spec.quantity))};
    std::optional<Input> minus;
    if (spec.quantity == Quantity::kRotationPressureInlet) {
      out.quantity = Quantity::kRotationPressure;
      out.name = "rotation_pressure";
      const auto position = static_cast<std::size_t>(outlet - map_.channels.data());
      minus = make_input(*outlet, position);
    }
    outputs_.push_back(out);
    inputs_.push_back(input);
    minus_inputs_.push_back(minus);
    const bool setpoint =
        spec.quantity == Quantity::kRotarySpeedSetpoint || spec.quantity == Quantity::kFeedSetpoint;
    // The head rests at the top of the mast through a rod change: a flat head position
    // is a dead transducer only when it lasts much longer.
    HealthSettings settings = options.health;
    if (spec.quantity == Quantity::kHeadPosition) {
      settings.flat_min_s = std::max(settings.flat_min_s, 120.0);
    }
    health_.emplace_back(settings, !setpoint);
  }
  const auto output_of = [&](Quantity quantity) {
    for (std::size_t c = 0; c < outputs_.size(); ++c) {
      if (outputs_[c].quantity == quantity) return static_cast<int>(c);
    }
    return -1;
  };
  const std::pair<Quantity, DepthSource> sources[] = {
      {Quantity::kHeadPosition, DepthSource::kHeadPosition},
      {Quantity::kBitDepth, DepthSource::kLoggedDepth},
      {Quantity::kHoleDepth, DepthSource::kLoggedDepth},
      {Quantity::kPenetrationRate, DepthSource::kPenetrationRate}};
  speed_channel_ = output_of(Quantity::kRotarySpeed);
  for (const auto& [quantity, source] : sources) {
    // A depth-indexed log's index is its depth: only a head position is rebuilt there.
    if (info.depth_indexed && source != DepthSource::kHeadPosition) break;
    depth_channel_ = output_of(quantity);
    if (depth_channel_ < 0) continue;
    depth_source_ = source;
    if (source != DepthSource::kHeadPosition) {
      logged_depth_ = LoggedDepthTracker(source, info.sample_rate_hz, options.depth);
    }
    break;
  }
  depth_needs_speed_ = speed_channel_ >= 0 && depth_source_ != DepthSource::kHeadPosition;
}

std::optional<std::size_t> RecordingReader::depth_channel() const {
  if (depth_channel_ < 0) return std::nullopt;
  return static_cast<std::size_t>(depth_channel_);
}

RecordingReader::~RecordingReader() {
  if (decoder_.joinable()) {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    decoder_.join();
  }
}

void RecordingReader::StartDecoder() {
  decoder_ = std::thread([this] { DecoderLoop(); });
}

void RecordingReader::DecoderLoop() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || (requested_ && !decoded_); });
    if (stopping_) return;
    const std::size_t frames = request_frames_;
    const bool depth = decoder_rebuilds_depth_;
    lock.unlock();
    std::size_t got = 0;
    std::exception_ptr error;
    double decode_s = 0.0;
    double depth_s = 0.0;
    try {
      const auto start = std::chrono::steady_clock::now();
      got = source_->ReadRaw(frames, next_raw_);
      decode_s = SecondsSince(start);
      if (depth && got > 0) {
        const auto depth_start = std::chrono::steady_clock::now();
        RebuildDepthFromRaw(next_raw_, got);
        depth_s = SecondsSince(depth_start);
      }
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    decoded_s_ = decode_s;
    decoded_depth_s_ = depth_s;
    decoded_frames_ = got;
    decode_error_ = error;
    decoded_ = true;
    wake_.notify_all();
  }
}

std::optional<std::size_t> RecordingReader::ChannelOf(Quantity quantity) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    if (outputs_[i].quantity == quantity) return i;
  }
  return std::nullopt;
}

double RecordingReader::Calibrate(const Input& input, double raw) const {
  if (input.affine) return input.scale * raw + input.shift;
  const double unit_value = input.spec->calibration.Apply(raw * input.volts_per_raw);
  return input.to_internal.factor * unit_value + input.to_internal.offset - input.minus_psi;
}

template <typename Raw>
void RecordingReader::CalibrateChannel(std::size_t c,
                                       const std::vector<Raw>& frames,
                                       double per_raw,
                                       std::size_t first,
                                       std::size_t count,
                                       double* value,
                                       double* normalised) const {
  const std::size_t width = static_cast<std::size_t>(source_->info().channels);
  const Input& input = inputs_[c];
  const std::optional<Input>& minus = minus_inputs_[c];
  const Raw* in = frames.data() + first * width + static_cast<std::size_t>(input.source_column);
  if (!minus && input.affine && normalised == nullptr) {
    for (std::size_t k = 0; k < count; ++k)
      value[k] = input.scale * (per_raw * in[k * width]) + input.shift;
  } else if (!minus && input.affine) {
    for (std::size_t k = 0; k < count; ++k) {
      const double raw = per_raw * in[k * width];
      value[k] = input.scale * raw + input.shift;
      normalised[k] = raw * input.normalised_per_raw;
    }
  } else {
    for (std::size_t k = 0; k < count; ++k) {
      const double raw = per_raw * in[k * width];
      value[k] = Calibrate(input, raw);
      const double raw_normalised = raw * input.normalised_per_raw;
      if (minus) {
        const double raw_out =
            per_raw * frames[(first + k) * width + static_cast<std::size_t>(minus->source_column)];
        value[k] -= Calibrate(*minus, raw_out);
        if (normalised != nullptr) {
          normalised[k] =
              std::max(std::abs(raw_normalised), std::abs(raw_out * minus->normalised_per_raw));
        }
      } else if (normalised != nullptr) {
        normalised[k] = raw_normalised;
      }
    }
  }
}

void RecordingReader::RebuildDepth(std::span<const double> index,
                                   std::span<const double> from,
                                   std::span<const double> speed) {
  DepthBlock& out = depth_block_;
  out.bit_depth_ft.resize(index.size());
  out.hole_depth_ft.resize(index.size());
  out.on_bottom.resize(index.size());
  const DepthColumns columns{out.bit_depth_ft, out.hole_depth_ft, &out.on_bottom};
  if (depth_source_ == DepthSource::kHeadPosition) {
    depth_.AddBlock(from, index, columns);
  } else {
    logged_depth_.AddBlock(from, index, speed, columns);
  }
}

void RecordingReader::RebuildDepthFromRaw(const RawFrames& raw, std::size_t got) {
  const auto calibrate = [&](int channel, std::vector<double>& values) {
    values.resize(got);
    const auto c = static_cast<std::size_t>(channel);
    if (raw.counts.empty()) {
      CalibrateChannel(c, raw.values, 1.0, 0, got, values.data(), nullptr);
    } else {
      CalibrateChannel(c, raw.counts, raw.value_per_count, 0, got, values.data(), nullptr);
    }
  };
  calibrate(depth_channel_, depth_block_.from);
  if (depth_needs_speed_) calibrate(speed_channel_, depth_block_.speed);
  RebuildDepth(
      std::span<const double>(raw.index).first(got), depth_block_.from,
      depth_needs_speed_ ? std::span<const double>(depth_block_.speed) : std::span<const double>());
}

void RecordingReader::TakeDepth(Block& block) {
  // The next rebuild fills the block's old columns.
  std::swap(block.bit_depth_ft, depth_block_.bit_depth_ft);
  std::swap(block.hole_depth_ft, depth_block_.hole_depth_ft);
  std::swap(block.on_bottom, depth_block_.on_bottom);
}

void RecordingReader::PlaceDepth() {
  using DepthThread = ReaderOptions::DepthThread;
  if (depth_thread_ != DepthThread::kBalanced) {
    decoder_rebuilds_depth_ = depth_thread_ == DepthThread::kDecoder;
    return;
  }
  // Moved only where the thread it goes to stays the quicker with it, so that it does not
  // go back and forth between two threads with about as much to do.
  const double depth = depth_s_per_frame_;
  if (!decoder_rebuilds_depth_) {
    decoder_rebuilds_depth_ = depth > 0.0 && decode_s_per_frame_ + depth < work_s_per_frame_;
  } else {
    decoder_rebuilds_depth_ = !(work_s_per_frame_ + depth < decode_s_per_frame_);
  }
}

bool RecordingReader::Next(Block& block, std::size_t frames) {
  std::size_t got = 0;
  bool depth_done = false;
  if (prefetch_) {
    std::unique_lock lock(mutex_);
    if (requested_) {
      wake_.wait(lock, [this] { return decoded_; });
      requested_ = decoded_ = false;
      if (decode_error_) std::rethrow_exception(std::exchange(decode_error_, nullptr));
      got = decoded_frames_;
      std::swap(raw_, next_raw_);
      depth_done = decoder_rebuilds_depth_;
      if (got > 0) {
        Average(decode_s_per_frame_, decoded_s_, got);
        if (depth_done) Average(depth_s_per_frame_, decoded_depth_s_, got);
      }
    } else {
      lock.unlock();
      got = source_->ReadRaw(frames, raw_);
      lock.lock();
    }
    if (got > 0 && depth_channel_ >= 0) {
      PlaceDepth();
      // The trackers take the blocks in order: this block's depth before the decoder's of
      // the next.
      if (decoder_rebuilds_depth_ && !depth_done) {
        const auto start = std::chrono::steady_clock::now();
        RebuildDepthFromRaw(raw_, got);
        Average(depth_s_per_frame_, SecondsSince(start), got);
        depth_done = true;
      }
    } else {
      decoder_rebuilds_depth_ = false;
    }
    // Taken before the decoder is asked for the next block, whose depth it may rebuild.
    if (depth_done && got > 0) TakeDepth(block);
    if (got > 0) {
      if (!decoder_.joinable()) StartDecoder();
      request_frames_ = frames;
      requested_ = true;
      wake_.notify_all();
    }
  } else {
    got = source_->ReadRaw(frames, raw_);
  }
  if (got == 0) return false;
  block.first_sample = samples_read_;
  block.index = raw_.index;
  block.channels.resize(outputs_.size());
  for (std::size_t c = 0; c < outputs_.size(); ++c) block.channels[c].resize(got);
  // In tiles of frames that stay in the first-level cache, a channel at a time within the
  // tile: each output is written in runs, not one value in every stream in turn, and its
  // health is judged on the tile while the tile is still in the cache. A tile is one frame
  // more than a whole number of the health watch's chunks: it judges a call's first sample
  // alone (the one before is not in the call), and the rest in chunks.
  constexpr std::size_t kTile = 32 * ChannelHealth::kChunk + 1;
  std::array<double, kTile> normalised;
  // The raw frames as doubles or as 16-bit counts (each `per_raw` times its double).
  const auto calibrate = [&]<typename Raw>(const std::vector<Raw>& frames, double per_raw) {
    for (std::size_t first = 0; first < got; first += kTile) {
      const std::size_t count = std::min(got - first, kTile);
      for (std::size_t c = 0; c < outputs_.size(); ++c) {
        double* value = block.channels[c].data() + first;
        CalibrateChannel(c, frames, per_raw, first, count, value,
                         watch_health_ ? normalised.data() : nullptr);
        if (watch_health_) {
          health_[c].AddBlock(std::span<const double>(value, count),
                              std::span<const double>(normalised.data(), count),
                              std::span<const double>(block.index).subspan(first, count));
        }
      }
    }
  };
  const auto work_start = std::chrono::steady_clock::now();
  if (raw_.counts.empty()) {
    calibrate(raw_.values, 1.0);
  } else {
    calibrate(raw_.counts, raw_.value_per_count);
  }
  if (prefetch_) Average(work_s_per_frame_, SecondsSince(work_start), got);
  // Gaps the source found so far: marked on every channel once.
  const auto& gaps = source_->gaps();
  for (; gaps_marked_ < gaps.size(); ++gaps_marked_) {
    for (ChannelHealth& health : health_) {
      health.Mark(Problem::kGap, -1, -1, gaps[gaps_marked_].first, gaps[gaps_marked_].second);
    }
  }
  if (depth_channel_ >= 0 && !depth_done) {
    const auto depth_start = std::chrono::steady_clock::now();
    RebuildDepth(block.index, block.channels[static_cast<std::size_t>(depth_channel_)],
                 depth_needs_speed_ ? std::span<const double>(
                                          block.channels[static_cast<std::size_t>(speed_channel_)])
                                    : std::span<const double>());
    TakeDepth(block);
    if (prefetch_) Average(depth_s_per_frame_, SecondsSince(depth_start), got);
  }
  samples_read_ += static_cast<std::int64_t>(got);
  return true;
}

void ReaderOptions::Validate() const {
  health.Validate();
  depth.Validate();
}

}  // namespace drillkit::acquisition

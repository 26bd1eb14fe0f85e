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
  fixed_share_ = options.decoder_share;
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
  if (depth_channel_ >= 0) output_order_.push_back(static_cast<std::size_t>(depth_channel_));
  if (depth_needs_speed_) output_order_.push_back(static_cast<std::size_t>(speed_channel_));
  depth_outputs_ = output_order_.size();
  for (std::size_t c = 0; c < outputs_.size(); ++c) {
    if (std::find(output_order_.begin(), output_order_.end(), c) == output_order_.end()) {
      output_order_.push_back(c);
    }
  }
  share_count_ = DecoderDepth(1) ? 1 + outputs_.size() - depth_outputs_ : outputs_.size();
  for (Decoded& decoded : ring_) decoded.columns.resize(outputs_.size());
  PlaceWork();
}

std::size_t RecordingReader::DecoderOutputs(std::size_t share) const {
  if (share == 0) return 0;
  return depth_outputs_ > 0 ? depth_outputs_ + share - 1 : share;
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
  std::size_t share = 0;
  for (std::size_t b = published_;; ++b) {
    wake_.wait(lock, [&] { return stopping_ || b - finished_ < kRing; });
    if (stopping_) return;
    const std::size_t frames = request_frames_;
    Decoded& decoded = ring_[b % kRing];
    lock.unlock();
    bool last = false;
    try {
      const auto start = std::chrono::steady_clock::now();
      decoded.frames = source_->ReadRaw(frames, decoded.raw);
      decoded.decode_s = SecondsSince(start);
      decoded.outputs_s = decoded.depth_s = 0.0;
      last = decoded.frames == 0;
      lock.lock();
      // A share it did not have on the block before is this thread's on that block: the
      // health watches and the depth trackers take the blocks in order.
      const std::size_t taken = last ? 0 : target_share_;
      if (taken > share) wake_.wait(lock, [&] { return stopping_ || finished_ >= b; });
      if (stopping_) return;
      share = taken;
      lock.unlock();
      decoded.share = share;
      const std::size_t outputs = DecoderOutputs(share);
      if (outputs > 0) {
        const auto outputs_start = std::chrono::steady_clock::now();
        CalibrateOutputs(decoded.raw, 0, decoded.frames,
                         std::span<const std::size_t>(output_order_).first(outputs),
                         decoded.columns);
        decoded.outputs_s = SecondsSince(outputs_start);
      }
      if (DecoderDepth(share)) {
        const auto depth_start = std::chrono::steady_clock::now();
        RebuildDepth(decoded.raw.index, decoded.columns, decoded.bit_depth_ft,
                     decoded.hole_depth_ft, decoded.on_bottom);
        decoded.depth_s = SecondsSince(depth_start);
      }
      decoded.error = nullptr;
    } catch (...) {
      decoded.error = std::current_exception();
      last = true;
    }
    if (!lock.owns_lock()) lock.lock();
    published_ = b + 1;
    wake_.notify_all();
    if (last) return;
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

void RecordingReader::CalibrateOutputs(const RawFrames& raw,
                                       std::size_t first,
                                       std::size_t count,
                                       std::span<const std::size_t> channels,
                                       std::vector<std::vector<double>>& columns) {
  for (const std::size_t c : channels) columns[c].resize(count);
  // A channel at a time within a tile: each output is written in runs, not one value in
  // every stream in turn, and its health is judged on the tile while the tile is still in the
  // cache. A tile is one frame more than a whole number of the health watch's chunks: it
  // judges a call's first sample alone (the one before is not in the call), and the rest in
  // chunks.
  constexpr std::size_t kTile = 8 * ChannelHealth::kChunk + 1;
  std::array<double, kTile> normalised;
  // The raw frames as doubles or as 16-bit counts (each `per_raw` times its double).
  const auto calibrate = [&]<typename Raw>(const std::vector<Raw>& frames, double per_raw) {
    for (std::size_t tile = 0; tile < count; tile += kTile) {
      const std::size_t n = std::min(count - tile, kTile);
      for (const std::size_t c : channels) {
        double* value = columns[c].data() + tile;
        CalibrateChannel(c, frames, per_raw, first + tile, n, value,
                         watch_health_ ? normalised.data() : nullptr);
        if (watch_health_) {
          health_[c].AddBlock(std::span<const double>(value, n),
                              std::span<const double>(normalised.data(), n),
                              std::span<const double>(raw.index).subspan(first + tile, n));
        }
      }
    }
  };
  if (raw.counts.empty()) {
    calibrate(raw.values, 1.0);
  } else {
    calibrate(raw.counts, raw.value_per_count);
  }
}

void RecordingReader::RebuildDepth(std::span<const double> index,
                                   const std::vector<std::vector<double>>& columns,
                                   std::vector<double>& bit_depth_ft,
                                   std::vector<double>& hole_depth_ft,
                                   std::vector<bool>& on_bottom) {
  bit_depth_ft.resize(index.size());
  hole_depth_ft.resize(index.size());
  on_bottom.resize(index.size());
  const DepthColumns out{bit_depth_ft, hole_depth_ft, &on_bottom};
  const std::vector<double>& from = columns[static_cast<std::size_t>(depth_channel_)];
  if (depth_source_ == DepthSource::kHeadPosition) {
    depth_.AddBlock(from, index, out);
  } else {
    logged_depth_.AddBlock(
        from, index,
        depth_needs_speed_
            ? std::span<const double>(columns[static_cast<std::size_t>(speed_channel_)])
            : std::span<const double>(),
        out);
  }
}

void RecordingReader::PlaceWork() {
  if (fixed_share_ != ReaderOptions::kBalanced) {
    target_share_ = std::min(static_cast<std::size_t>(fixed_share_), share_count_);
    return;
  }
  // The two threads' seconds per frame with `share` on the decoder; until the decoder has
  // done a kind of work, its cost there is taken as this thread's.
  const double n = static_cast<double>(outputs_.size());
  const auto on_decoder = [&](double decoder, double reader) {
    return decoder > 0.0 ? decoder : reader;
  };
  const double decoder_output =
      on_decoder(decoder_costs_.output_s_per_frame, reader_costs_.output_s_per_frame);
  const double decoder_depth =
      on_decoder(decoder_costs_.depth_s_per_frame, reader_costs_.depth_s_per_frame);
  const double reader_depth =
      on_decoder(reader_costs_.depth_s_per_frame, decoder_costs_.depth_s_per_frame);
  const auto decoder = [&](std::size_t share) {
    return decode_s_per_frame_ + static_cast<double>(DecoderOutputs(share)) * decoder_output +
           (DecoderDepth(share) ? decoder_depth : 0.0);
  };
  const auto reader = [&](std::size_t share) {
    return (n - static_cast<double>(DecoderOutputs(share))) * reader_costs_.output_s_per_frame +
           (DecoderDepth(share) || depth_outputs_ == 0 ? 0.0 : reader_depth);
  };
  // A share moves only where the thread it goes to stays the quicker with it, so that it
  // does not go back and forth between two threads with about as much to do.
  std::size_t& share = target_share_;
  while (share < share_count_ && decoder(share + 1) < reader(share + 1)) ++share;
  while (share > 0 && reader(share - 1) < decoder(share - 1)) --share;
}

bool RecordingReader::Next(Block& block, std::size_t frames) {
  if (at_end_ || frames == 0) return false;
  Decoded* current = &ring_[0];
  if (prefetch_) {
    std::unique_lock lock(mutex_);
    request_frames_ = frames;
    if (!decoder_.joinable()) StartDecoder();
    wake_.wait(lock, [this] { return published_ > finished_; });
    current = &ring_[finished_ % kRing];
    if (current->error) {
      at_end_ = true;
      std::rethrow_exception(current->error);
    }
    if (offset_ == 0 && current->frames > 0) {
      const std::size_t outputs = DecoderOutputs(current->share);
      Average(decode_s_per_frame_, current->decode_s, current->frames);
      if (outputs > 0) {
        Average(decoder_costs_.output_s_per_frame,
                current->outputs_s / static_cast<double>(outputs), current->frames);
      }
      if (DecoderDepth(current->share)) {
        Average(decoder_costs_.depth_s_per_frame, current->depth_s, current->frames);
      }
      PlaceWork();
    }
  } else if (offset_ == 0) {
    current->frames = source_->ReadRaw(frames, current->raw);
  }
  Decoded& decoded = *current;
  if (decoded.frames == 0) {
    at_end_ = true;
    return false;
  }
  // A block of the decoder's larger than asked for is given out in parts.
  const std::size_t count = std::min(frames, decoded.frames - offset_);
  const bool whole = offset_ == 0 && count == decoded.frames;
  const auto part = [&]<typename Column>(Column& to, Column& from) {
    if (whole) {
      std::swap(to, from);
    } else {
      to.assign(from.begin() + static_cast<std::ptrdiff_t>(offset_),
                from.begin() + static_cast<std::ptrdiff_t>(offset_ + count));
    }
  };
  block.first_sample = samples_read_;
  block.index.assign(decoded.raw.index.begin() + static_cast<std::ptrdiff_t>(offset_),
                     decoded.raw.index.begin() + static_cast<std::ptrdiff_t>(offset_ + count));
  block.channels.resize(outputs_.size());
  const std::size_t decoder_outputs = DecoderOutputs(decoded.share);
  for (std::size_t k = 0; k < decoder_outputs; ++k) {
    part(block.channels[output_order_[k]], decoded.columns[output_order_[k]]);
  }
  const auto mine = std::span<const std::size_t>(output_order_).subspan(decoder_outputs);
  const auto work_start = std::chrono::steady_clock::now();
  CalibrateOutputs(decoded.raw, offset_, count, mine, block.channels);
  const double work_s = SecondsSince(work_start);
  // Gaps the source found so far, marked on every channel once: only a text export has them,
  // and it is read on this thread.
  const auto& gaps = source_->gaps();
  for (; gaps_marked_ < gaps.size(); ++gaps_marked_) {
    for (ChannelHealth& health : health_) {
      health.Mark(Problem::kGap, -1, -1, gaps[gaps_marked_].first, gaps[gaps_marked_].second);
    }
  }
  double depth_s = 0.0;
  if (DecoderDepth(decoded.share)) {
    part(block.bit_depth_ft, decoded.bit_depth_ft);
    part(block.hole_depth_ft, decoded.hole_depth_ft);
    part(block.on_bottom, decoded.on_bottom);
  } else if (depth_channel_ >= 0) {
    const auto depth_start = std::chrono::steady_clock::now();
    RebuildDepth(block.index, block.channels, block.bit_depth_ft, block.hole_depth_ft,
                 block.on_bottom);
    depth_s = SecondsSince(depth_start);
  }
  samples_read_ += static_cast<std::int64_t>(count);
  offset_ += count;
  if (!mine.empty()) {
    Average(reader_costs_.output_s_per_frame, work_s / static_cast<double>(mine.size()), count);
  }
  if (depth_s > 0.0) Average(reader_costs_.depth_s_per_frame, depth_s, count);
  if (offset_ == decoded.frames) {
    offset_ = 0;
    if (prefetch_) {
      const std::lock_guard lock(mutex_);
      ++finished_;
      wake_.notify_all();
    }
  }
  return true;
}

void ReaderOptions::Validate() const {
  SettingsCheck("reader").That(decoder_share >= kBalanced, "decoder_share",
                               "kBalanced (-1) or a share of 0 or more");
  health.Validate();
  depth.Validate();
}

}  // namespace drillkit::acquisition

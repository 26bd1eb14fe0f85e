#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/simd.h"

namespace drillkit::acquisition {

// What is wrong with a span of one channel.
enum class Problem {
  kNonFinite,  // NaN or infinite samples (or a text export's missing cells)
  kGap,        // no data: text rows too far apart
  kClipped,    // at the recorder's full scale
  kFlat,       // not changing at all: a dead transducer (section 4.2's bailing air)
  kSpike,      // a single sample far off both neighbours
};
const char* ProblemName(Problem problem);

struct InvalidSpan {
  Problem problem;
  std::int64_t first_sample = 0;  // inclusive
  std::int64_t last_sample = 0;   // inclusive
  double start_s = 0.0;           // index (time or depth) of the first and last sample
  double end_s = 0.0;
};

struct HealthSettings {
  double flat_min_s = 5.0;              // unchanged this long (in index units) is a dead channel
  double clip_fraction = 0.999;         // |normalised sample| at or above this is clipped
  double spike_factor = 12.0;           // a jump this many times the typical jump, out and back
  double spike_memory_samples = 200.0;  // the typical jump is an average over about this many

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// Watches one channel sample by sample and collects its invalid spans. Each sample is
// judged on its value, its raw normalised sample (for clipping; pass 0 when unknown) and its
// index. A spike is decided one sample late (it needs the next one), so the last sample of a
// recording is never called a spike.
class ChannelHealth {
 public:
  // `detect_flat` false for channels that are constant by design (set-points). AddBlock's
  // vector kernel is `target`'s (the active one unless a test chooses); throws
  // drillkit::Error when this CPU lacks it.
  explicit ChannelHealth(HealthSettings settings = {},
                         bool detect_flat = true,
                         SimdTarget target = ActiveSimdTarget());

  void Add(double value, double normalised, double index);
  // The same for a block: values[k], normalised[k], index[k], with the same spans. Keeps the
  // state in locals over the block, and judges runs of kChunk ordinary samples (finite,
  // within full scale, changing or not yet flat for long, no spike) in vector lanes, the
  // typical jump's recurrence over them in closed form.
  void AddBlock(std::span<const double> values,
                std::span<const double> normalised,
                std::span<const double> index);
  // Marks [first, last] as `problem` directly (gaps the source reported).
  void Mark(Problem problem, std::int64_t first, std::int64_t last, double start, double end);

  const std::vector<InvalidSpan>& spans() const { return spans_; }
  // How far before the newest sample's index a span found later can begin: a flat run is
  // found flat_min_s after it began (a spike one sample late, a gap at its first sample).
  double look_back() const { return detect_flat_ ? settings_.flat_min_s : 0.0; }
  // Whether sample k is inside an invalid span found so far.
  bool IsInvalid(std::int64_t sample) const;

  // AddBlock's chunks: kChunk samples judged at once by a vector kernel (health.cc), which
  // takes these.
  static constexpr std::size_t kChunk = 32;
  struct ChunkConstants {
    double share_weights[kChunk];  // w (1 - w)^(31 - j): jump j's share of the typical jump
    double keep_chunk;             // (1 - w)^32: the typical jump's share of itself
    double spike_factor;
    double quantum;
    double clip;
    double flat_min;  // flat_min_s, or infinity where flat is not detected
  };
  struct ChunkRun {
    double typical_jump;
    double flat_start;         // the flat run's first index
    std::size_t last_changed;  // the last sample that changed, in the block, or kNoChange
    bool flat_reported;        // the flat run is a span already
  };
  static constexpr std::size_t kNoChange = std::numeric_limits<std::size_t>::max();
  struct ChunkBlock {  // the samples from the first to judge (values[-1] the one before)
    const double* values;
    const double* normalised;
    const double* index;
    std::size_t count;
  };
  using ChunkKernel = std::size_t (*)(const ChunkConstants& constants,
                                      const ChunkBlock& block,
                                      ChunkRun& run);

 private:
  void Record(Problem problem, std::int64_t sample, double index);

  HealthSettings settings_;
  bool detect_flat_;
  double steady_weight_;  // 1 / spike_memory_samples
  std::vector<InvalidSpan> spans_;
  std::int64_t count_ = 0;
  // Flat detection.
  double flat_value_ = 0.0;
  std::int64_t flat_first_ = 0;
  double flat_start_ = 0.0;
  bool flat_reported_ = false;
  // Spike detection: the previous two samples and the typical absolute jump.
  double previous_ = 0.0;
  double before_previous_ = 0.0;
  double previous_index_ = 0.0;
  double previous_jump_ = 0.0;
  double typical_jump_ = 0.0;
  // The smallest non-zero jump seen: the channel's resolution (an A/D step), under which no
  // jump counts as a spike however quiet the channel is.
  double quantum_ = std::numeric_limits<double>::infinity();
  std::int64_t last_spike_ = -2;
  std::int64_t finite_run_ = 0;
  ChunkConstants chunk_constants_{};
  ChunkKernel chunk_kernel_;
};

}  // namespace drillkit::acquisition

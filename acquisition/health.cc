#include "acquisition/health.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/settings_check.h"
#include "core/vector_lanes.h"

namespace drillkit::acquisition {
namespace {

constexpr std::size_t kChunk = ChannelHealth::kChunk;
using ChunkConstants = ChannelHealth::ChunkConstants;
using ChunkRun = ChannelHealth::ChunkRun;
using ChunkBlock = ChannelHealth::ChunkBlock;

// Whether the 32 samples values[0..32) (values[-1] the one before, already judged) are all
// as AddBlock's scalar loop finds an ordinary sample: finite, within full scale, a jump of 0
// or at least the quantum, and no spike. No spike is judged by a bound: a spike needs a jump
// beyond spike_factor times max(t_i, quantum), where the typical jump t_i before sample i is
// never below (1 - w)^32 t for t before the chunk (t_i = (1 - w)^i t + a sum of jumps, none
// negative), so jumps all within `bound`, spike_factor times max((1 - w)^32 t, quantum), hold
// none. A chunk with a larger jump goes through the scalar rules, which judge it exactly.
// The typical jump after the chunk is the recurrence's closed form, (1 - w)^32 t + sum_j
// w (1 - w)^(31-j) a_j: from chunk to chunk only one multiply-add waits on the one before,
// and the lanes are summed once in 32 samples. `changed` gets bit j set where sample j
// differs from the one before (for the flat runs), so that the chunk loop finds the last
// change without a branch on the data.
static_assert(kChunk == 32, "a chunk's changes are the 32 bits of a word");
template <std::size_t L>
[[gnu::always_inline]] inline bool OrdinaryChunk(const ChunkConstants& constants,
                                                 const double* values,
                                                 const double* normalised,
                                                 double bound,
                                                 double* share,
                                                 unsigned* changed) {
  using Lanes = Vector<L>;
  using Mask = drillkit::Mask<L>;
  constexpr long long kMagnitude = 0x7fffffffffffffff;
  Mask lane_bits;
  for (std::size_t i = 0; i < L; ++i) lane_bits[i] = 1LL << i;
  // The samples summed in lanes before the lanes are summed, and the sums kept apart so that
  // the steps' multiply-adds do not wait on each other through the chunk; on two lanes, with
  // sixteen registers, a part of 8 samples and one sum, or the sums would not fit.
  constexpr std::size_t kPart = L == 2 ? 8 : kChunk;
  constexpr std::size_t kSums = L == 2 ? 1 : 2;
  long long every = -1, bits = 0;
  double sum = 0.0;
  for (std::size_t part = 0; part < kChunk; part += kPart) {
    Mask all[kSums];
    Mask changes[kSums] = {};
    Lanes shares[kSums] = {};
    for (Mask& lanes : all) lanes = ~Mask{};
    for (std::size_t h = part; h < part + kPart; h += kSums * L) {
      for (std::size_t k = 0; k < kSums; ++k) {
        const std::size_t at = h + k * L;
        Lanes x, before, norm, weight;
        Load<L>(x, values + at);
        Load<L>(before, values + at - 1);
        Load<L>(norm, normalised + at);
        Load<L>(weight, constants.share_weights + at);
        const Lanes size = reinterpret_cast<Lanes>(reinterpret_cast<Mask>(x - before) & kMagnitude);
        const Lanes norm_size = reinterpret_cast<Lanes>(reinterpret_cast<Mask>(norm) & kMagnitude);
        const Mask zero = size == 0.0;
        all[k] &= (x - x == 0.0) & (norm_size < constants.clip) &
                  (zero | (size >= constants.quantum)) & (size <= bound);
        shares[k] += weight * size;
        changes[k] |= ~zero & (lane_bits << at);
      }
    }
    for (std::size_t k = 0; k < kSums; ++k) {
      for (std::size_t i = 0; i < L; ++i) {
        every &= all[k][i], bits |= changes[k][i], sum += shares[k][i];
      }
    }
  }
  *share = sum;
  *changed = static_cast<unsigned>(bits);
  return every != 0;
}

// Judges chunk after chunk from values[0] (`count` samples, values[-1] the one before) while
// they are ordinary and no flat run can reach flat_min_s inside them; returns the chunks
// judged, with `run` moved past them.
template <std::size_t L>
[[gnu::always_inline]] inline std::size_t OrdinaryChunks(const ChunkConstants& constants,
                                                         const ChunkBlock& block,
                                                         ChunkRun& run) {
  const double* values = block.values;
  const double* normalised = block.normalised;
  const double* index = block.index;
  const std::size_t count = block.count;
  double typical = run.typical_jump;
  std::size_t done = 0;
  for (; done + kChunk <= count; done += kChunk) {
    const double bound =
        constants.spike_factor * std::max(constants.keep_chunk * typical, constants.quantum);
    double share = 0.0;
    unsigned changed = 0;
    if (!OrdinaryChunk<L>(constants, values + done, normalised + done, bound, &share, &changed))
      break;
    if (run.flat_reported) {
      // A flat run already reported goes on while nothing changes.
      if (changed != 0) break;
    } else {
      // The flat run before the chunk must not reach flat_min_s inside it (a chunk whose
      // first sample changes ends it before; judging it anyway only sends the chunk to the
      // exact scalar rules); then it is the last changed sample's, or goes on.
      const double flat_start =
          run.last_changed == ChannelHealth::kNoChange ? run.flat_start : index[run.last_changed];
      if (index[done + kChunk - 1] - flat_start >= constants.flat_min) break;
      const std::size_t last =
          done + kChunk - 1 -
          static_cast<std::size_t>(std::countl_zero(static_cast<std::uint32_t>(changed)));
      run.last_changed = changed != 0 ? last : run.last_changed;
    }
    typical = constants.keep_chunk * typical + share;
  }
  run.typical_jump = typical;
  if (run.last_changed != ChannelHealth::kNoChange) run.flat_start = index[run.last_changed];
  return done / kChunk;
}

std::size_t OrdinaryChunksBaseline(const ChunkConstants& c, const ChunkBlock& b, ChunkRun& run) {
  return OrdinaryChunks<2>(c, b, run);
}
#if defined(__x86_64__)
[[gnu::target("avx2,fma")]] std::size_t OrdinaryChunksAvx2(const ChunkConstants& c,
                                                           const ChunkBlock& b,
                                                           ChunkRun& run) {
  return OrdinaryChunks<4>(c, b, run);
}
[[gnu::target("avx512f")]] std::size_t OrdinaryChunksAvx512(const ChunkConstants& c,
                                                            const ChunkBlock& b,
                                                            ChunkRun& run) {
  return OrdinaryChunks<4>(c, b, run);
}
#endif

}  // namespace

const char* ProblemName(Problem problem) {
  switch (problem) {
    case Problem::kNonFinite:
      return "non-finite";
    case Problem::kGap:
      return "gap";
    case Problem::kClipped:
      return "clipped";
    case Problem::kFlat:
      return "flat";
    case Problem::kSpike:
      return "spike";
  }
  return "unknown";
}

ChannelHealth::ChannelHealth(HealthSettings settings, bool detect_flat, SimdTarget target)
    : settings_(settings),
      detect_flat_(detect_flat),
      steady_weight_(1.0 / settings.spike_memory_samples),
      chunk_kernel_(OrdinaryChunksBaseline) {
  const double keep = 1.0 - steady_weight_;
  double power = 1.0;
  for (std::size_t j = kChunk; j-- > 0; power *= keep)
    chunk_constants_.share_weights[j] = steady_weight_ * power;
  chunk_constants_.keep_chunk = power;
  chunk_constants_.spike_factor = settings.spike_factor;
  chunk_constants_.clip = settings.clip_fraction;
  chunk_constants_.flat_min =
      detect_flat ? settings.flat_min_s : std::numeric_limits<double>::infinity();
  RequireSimdTarget(target);
#if defined(__x86_64__)
  if (target == SimdTarget::kAvx2) chunk_kernel_ = OrdinaryChunksAvx2;
  if (target == SimdTarget::kAvx512) chunk_kernel_ = OrdinaryChunksAvx512;
#endif
}

void ChannelHealth::Record(Problem problem, std::int64_t sample, double index) {
  if (!spans_.empty()) {
    InvalidSpan& last = spans_.back();
    if (last.problem == problem && last.last_sample + 1 >= sample) {
      last.last_sample = std::max(last.last_sample, sample);
      last.end_s = std::max(last.end_s, index);
      return;
    }
  }
  spans_.push_back({problem, sample, sample, index, index});
}

void ChannelHealth::Mark(
    Problem problem, std::int64_t first, std::int64_t last, double start, double end) {
  spans_.push_back({problem, first, last, start, end});
}

void ChannelHealth::Add(double value, double normalised, double index) {
  const std::int64_t k = count_++;
  if (!std::isfinite(value)) [[unlikely]] {
    Record(Problem::kNonFinite, k, index);
    finite_run_ = 0;
    flat_first_ = k + 1;
    flat_reported_ = false;
    return;
  }
  if (std::abs(normalised) >= settings_.clip_fraction) [[unlikely]] {
    Record(Problem::kClipped, k, index);
  }

  // Flat: the same value since flat_first_.
  if (finite_run_ == 0 || value != flat_value_) {
    flat_value_ = value;
    flat_first_ = k;
    flat_start_ = index;
    flat_reported_ = false;
  } else if (detect_flat_ && index - flat_start_ >= settings_.flat_min_s) {
    if (!flat_reported_) {
      spans_.push_back({Problem::kFlat, flat_first_, k, flat_start_, index});
      flat_reported_ = true;
    } else {
      spans_.back().last_sample = k;
      spans_.back().end_s = index;
    }
  }

  // Spike at the previous sample: out from the one before and back at this one, both jumps
  // large against the typical jump and of opposite sign, landing near where it left.
  const double jump = value - previous_;
  if (jump != 0.0 && finite_run_ >= 1) quantum_ = std::min(quantum_, std::abs(jump));
  if (finite_run_ >= 2) {
    const double limit = settings_.spike_factor * std::max(typical_jump_, quantum_);
    if (std::abs(previous_jump_) > limit && std::abs(jump) > limit && previous_jump_ * jump < 0.0 &&
        std::abs(value - before_previous_) < 0.5 * std::abs(previous_jump_)) [[unlikely]] {
      Record(Problem::kSpike, k - 1, previous_index_);
      last_spike_ = k - 1;
    }
  }
  if (finite_run_ >= 1 && last_spike_ < k - 1) {
    // The typical jump: a running mean over the first jumps, then an exponential average
    // with a memory of spike_memory_samples; a spike's own jumps are left out.
    const double weight = finite_run_ < settings_.spike_memory_samples
                              ? 1.0 / static_cast<double>(finite_run_)
                              : steady_weight_;
    typical_jump_ += (std::abs(jump) - typical_jump_) * weight;
  }
  before_previous_ = previous_;
  previous_ = value;
  previous_jump_ = jump;
  previous_index_ = index;
  ++finite_run_;
}

void ChannelHealth::AddBlock(std::span<const double> values,
                             std::span<const double> normalised,
                             std::span<const double> index) {
  // The common case, a finite sample within full scale that changes, neither flat nor a
  // spike, runs on locals; anything else goes through Add with the state written back.
  double previous = previous_;
  double before_previous = before_previous_;
  double previous_jump = previous_jump_;
  double typical = typical_jump_;
  std::int64_t run = finite_run_;
  std::int64_t k = count_;
  const double clip = settings_.clip_fraction;
  const double factor = settings_.spike_factor;
  const double memory = settings_.spike_memory_samples;
  const auto store = [&] {
    previous_ = previous;
    before_previous_ = before_previous;
    previous_jump_ = previous_jump;
    typical_jump_ = typical;
    finite_run_ = run;
    count_ = k;
  };
  // A chunk the kernel refused goes one by one, not into the kernel again at each sample.
  std::size_t one_by_one_until = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    // Chunks of kChunk samples at once, each judged as below, while they are all ordinary
    // and no flat run can reach flat_min_s inside them; otherwise one by one below.
    if (i >= 1 && i >= one_by_one_until && i + kChunk <= values.size() && run >= 2 &&
        run >= memory && last_spike_ < k - 1) {
      chunk_constants_.quantum = quantum_;
      ChunkRun chunks{typical, flat_start_, kNoChange, flat_reported_};
      const std::size_t judged = kChunk * chunk_kernel_(chunk_constants_,
                                                        {values.data() + i, normalised.data() + i,
                                                         index.data() + i, values.size() - i},
                                                        chunks);
      if (judged > 0) {
        if (chunks.last_changed != kNoChange) {
          flat_value_ = values[i + chunks.last_changed];
          flat_first_ = k + static_cast<std::int64_t>(chunks.last_changed);
          flat_start_ = chunks.flat_start;
        }
        if (flat_reported_) {
          spans_.back().last_sample = k + static_cast<std::int64_t>(judged) - 1;
          spans_.back().end_s = index[i + judged - 1];
        }
        typical = chunks.typical_jump;
        i += judged;
        before_previous = values[i - 2];
        previous = values[i - 1];
        previous_jump = previous - before_previous;
        previous_index_ = index[i - 1];
        run += static_cast<std::int64_t>(judged);
        k += static_cast<std::int64_t>(judged);
      }
      if (i + kChunk <= values.size()) one_by_one_until = i + kChunk;
    }
    if (i >= values.size()) break;
    const double value = values[i];
    const double jump = value - previous;
    const double limit = factor * std::max(typical, quantum_);
    const bool same = value == flat_value_;
    // A flat run that has just reached flat_min_s needs Add to open its span.
    const bool flat_opens =
        same && detect_flat_ && !flat_reported_ && index[i] - flat_start_ >= settings_.flat_min_s;
    const bool ordinary = std::isfinite(value) && std::abs(normalised[i]) < clip && run >= 2 &&
                          (jump == 0.0 || std::abs(jump) >= quantum_) && run >= memory &&
                          !flat_opens && last_spike_ < k - 1 &&
                          !(std::abs(previous_jump) > limit && std::abs(jump) > limit);
    if (!ordinary) [[unlikely]] {
      store();
      Add(value, normalised[i], index[i]);
      previous = previous_;
      before_previous = before_previous_;
      previous_jump = previous_jump_;
      typical = typical_jump_;
      run = finite_run_;
      k = count_;
      continue;
    }
    // As Add, for this case: a new value restarts the flat run, a reported flat run grows;
    // the typical jump moves.
    if (!same) {
      flat_value_ = value;
      flat_first_ = k;
      flat_start_ = index[i];
      flat_reported_ = false;
    } else if (flat_reported_) {
      spans_.back().last_sample = k;
      spans_.back().end_s = index[i];
    }
    typical += (std::abs(jump) - typical) * steady_weight_;
    before_previous = previous;
    previous = value;
    previous_jump = jump;
    previous_index_ = index[i];
    ++run;
    ++k;
  }
  store();
}

bool ChannelHealth::IsInvalid(std::int64_t sample) const {
  for (const InvalidSpan& span : spans_) {
    if (sample >= span.first_sample && sample <= span.last_sample) return true;
  }
  return false;
}

void HealthSettings::Validate() const {
  SettingsCheck("health")
      .Positive(flat_min_s, "flat_min_s")
      .Within(clip_fraction, 0.0, 1.0, "clip_fraction")
      .That(std::isfinite(spike_factor) && spike_factor > 1.0, "spike_factor", "a factor above 1")
      .That(std::isfinite(spike_memory_samples) && spike_memory_samples >= 1.0,
            "spike_memory_samples", "at least 1 sample");
}

}  // namespace drillkit::acquisition

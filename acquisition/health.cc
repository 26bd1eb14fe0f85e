#include "acquisition/health.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "core/settings_check.h"
#include "core/vector_lanes.h"

namespace drillkit::acquisition {
namespace {

constexpr std::size_t kChunk = 8;
// The chunk kernel's state.
enum State { kTypical, kQuantum, kSpikeFactor, kClip };
// The chunk weights (ChannelHealth's chunk_weights_), for the typical jump t_i before chunk
// sample i from t before the chunk and the absolute jumps a_j: t_i = (1 - w)^i t +
// sum_{j<i} w (1 - w)^(i-1-j) a_j. They hold (1 - w)^i for i < 8, then for each j < 8 the
// column w (1 - w)^(i-1-j) over i (0 for i <= j), then the weights of t_8, w (1 - w)^(7-j),
// and (1 - w)^8.
constexpr std::size_t kAfter = kChunk * (kChunk + 1);
constexpr std::size_t kAfterPower = kAfter + kChunk;

// Whether the 8 samples values[0..8) (values[-1] and values[-2] the two before, already
// judged) are all as AddBlock's scalar loop finds an ordinary sample: finite, within full
// scale, a jump of 0 or at least the quantum, and no spike (the jump before and this one both
// beyond spike_factor times the typical jump). The typical jumps come from the closed form,
// so that from chunk to chunk only one multiply-add waits on the one before, and no branch
// depends on the data. L lanes a vector, 8 / L vectors. `repeats` has bit i set where sample
// i repeats the one before (for the flat runs, which the caller follows).
template <std::size_t L>
[[gnu::always_inline]] inline bool OrdinaryChunk(const double* weights,
                                                 const double* values,
                                                 const double* normalised,
                                                 const double* state,
                                                 double* typical_after,
                                                 unsigned* repeats) {
  using Lanes = Vector<L>;
  using Mask = drillkit::Mask<L>;
  constexpr long long kMagnitude = 0x7fffffffffffffff;
  double sizes[kChunk];
  double shares[2] = {0.0, 0.0};  // the jumps' share of t_8, in two partial sums
  unsigned repeat = 0;
  const double* previous = values - 1;  // previous[j] is the sample before values[j]
  for (std::size_t j = 0; j < kChunk; ++j) {
    sizes[j] = std::abs(values[j] - previous[j]);
    shares[j % 2] += weights[kAfter + j] * sizes[j];
    repeat |= static_cast<unsigned>(sizes[j] == 0.0) << j;
  }
  const double quantum = state[kQuantum];
  Mask all = ~Mask{};
  for (std::size_t h = 0; h < kChunk; h += L) {
    Lanes x, before, twice_before, norm, typical, column;
    Load<L>(x, values + h);
    Load<L>(before, values + h - 1);
    Load<L>(twice_before, values + h - 2);
    Load<L>(norm, normalised + h);
    Load<L>(typical, weights + h);
    typical *= state[kTypical];
    for (std::size_t j = 0; j < h + L - 1; ++j) {
      Load<L>(column, weights + kChunk * (j + 1) + h);
      typical += column * sizes[j];
    }
    const Lanes size = reinterpret_cast<Lanes>(reinterpret_cast<Mask>(x - before) & kMagnitude);
    const Lanes size_before =
        reinterpret_cast<Lanes>(reinterpret_cast<Mask>(before - twice_before) & kMagnitude);
    const Lanes norm_size = reinterpret_cast<Lanes>(reinterpret_cast<Mask>(norm) & kMagnitude);
    const Mask larger = typical > quantum;
    const Lanes floor =
        reinterpret_cast<Lanes>((larger & reinterpret_cast<Mask>(typical)) |
                                (~larger & reinterpret_cast<Mask>(quantum - Lanes{})));
    const Lanes limit = state[kSpikeFactor] * floor;
    all &= (x - x == 0.0) & (norm_size < state[kClip]) & ((size == 0.0) | (size >= quantum)) &
           ~((size_before > limit) & (size > limit));
  }
  long long every = -1;
  for (std::size_t i = 0; i < L; ++i) every &= all[i];
  *typical_after = (shares[0] + shares[1]) + weights[kAfterPower] * state[kTypical];
  *repeats = repeat;
  return every != 0;
}

bool OrdinaryChunkBaseline(
    const double* w, const double* v, const double* n, const double* s, double* t, unsigned* r) {
  return OrdinaryChunk<2>(w, v, n, s, t, r);
}
#if defined(__x86_64__)
[[gnu::target("avx2,fma")]] bool OrdinaryChunkAvx2(
    const double* w, const double* v, const double* n, const double* s, double* t, unsigned* r) {
  return OrdinaryChunk<4>(w, v, n, s, t, r);
}
[[gnu::target("avx512f")]] bool OrdinaryChunkAvx512(
    const double* w, const double* v, const double* n, const double* s, double* t, unsigned* r) {
  return OrdinaryChunk<4>(w, v, n, s, t, r);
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
      chunk_kernel_(OrdinaryChunkBaseline) {
  const double keep = 1.0 - steady_weight_;
  double power = 1.0;
  for (std::size_t i = 0; i < kChunk; ++i, power *= keep) chunk_weights_[i] = power;
  chunk_weights_[kAfterPower] = power;
  for (std::size_t j = 0; j < kChunk; ++j) {
    double share = steady_weight_;
    for (std::size_t i = j + 1; i < kChunk; ++i, share *= keep)
      chunk_weights_[kChunk * (j + 1) + i] = share;
    chunk_weights_[kAfter + j] = share;
  }
  RequireSimdTarget(target);
#if defined(__x86_64__)
  if (target == SimdTarget::kAvx2) chunk_kernel_ = OrdinaryChunkAvx2;
  if (target == SimdTarget::kAvx512) chunk_kernel_ = OrdinaryChunkAvx512;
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
  double chunk_state[] = {0.0, 0.0, factor, clip};
  for (std::size_t i = 0; i < values.size(); ++i) {
    // kChunk samples at once, each judged as below, when they are all ordinary and no flat
    // run can reach flat_min_s inside them; otherwise they go one by one below.
    while (i >= 2 && i + kChunk <= values.size() && run >= 2 && run >= memory &&
           last_spike_ < k - 1 && !flat_reported_) {
      chunk_state[kTypical] = typical;
      chunk_state[kQuantum] = quantum_;
      double typical_after = 0.0;
      unsigned repeats = 0;
      if (!chunk_kernel_(chunk_weights_.data(), values.data() + i, normalised.data() + i,
                         chunk_state, &typical_after, &repeats) ||
          (repeats != 0 && detect_flat_ &&
           index[i + kChunk - 1] - flat_start_ >= settings_.flat_min_s)) {
        break;
      }
      // The flat run is the last changed sample's, or goes on through the chunk.
      const unsigned changed = ~repeats & ((1u << kChunk) - 1);
      if (changed != 0) {
        const auto lane = static_cast<std::size_t>(std::bit_width(changed) - 1);
        flat_value_ = values[i + lane];
        flat_first_ = k + static_cast<std::int64_t>(lane);
        flat_start_ = index[i + lane];
      }
      typical = typical_after;
      before_previous = values[i + kChunk - 2];
      previous = values[i + kChunk - 1];
      previous_jump = previous - before_previous;
      previous_index_ = index[i + kChunk - 1];
      run += static_cast<std::int64_t>(kChunk);
      k += static_cast<std::int64_t>(kChunk);
      i += kChunk;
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

#include "acquisition/health.h"

#include <cmath>

#include "core/settings_check.h"

namespace drillkit::acquisition {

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

ChannelHealth::ChannelHealth(HealthSettings settings, bool detect_flat)
    : settings_(settings),
      detect_flat_(detect_flat),
      steady_weight_(1.0 / settings.spike_memory_samples) {}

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
  for (std::size_t i = 0; i < values.size(); ++i) {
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

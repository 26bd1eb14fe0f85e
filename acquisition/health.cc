#include "acquisition/health.h"

#include <cmath>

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
    : settings_(settings), detect_flat_(detect_flat) {}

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
  if (!std::isfinite(value)) {
    Record(Problem::kNonFinite, k, index);
    finite_run_ = 0;
    flat_first_ = k + 1;
    flat_reported_ = false;
    return;
  }
  if (std::abs(normalised) >= settings_.clip_fraction) Record(Problem::kClipped, k, index);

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

  // Spike at the previous sample: out from before_previous_ and back at this one, both
  // jumps large against the typical jump and of opposite sign.
  if (finite_run_ >= 2 && typical_jump_ > 0.0) {
    const double out = previous_ - before_previous_;
    const double back = value - previous_;
    const double limit = settings_.spike_factor * typical_jump_;
    if (std::abs(out) > limit && std::abs(back) > limit && out * back < 0.0 &&
        std::abs(value - before_previous_) < 0.5 * std::abs(out)) {
      Record(Problem::kSpike, k - 1, previous_index_);
    }
  }
  if (finite_run_ >= 1) {
    const double jump = std::abs(value - previous_);
    const double memory = settings_.spike_memory_samples;
    // Average of recent jumps, the first ones weighted equally; a spike's own jumps are
    // left out so that it does not hide the next one.
    const bool in_spike = !spans_.empty() && spans_.back().problem == Problem::kSpike &&
                          spans_.back().last_sample >= k - 1;
    if (!in_spike) {
      const double n = std::min(static_cast<double>(finite_run_), memory);
      typical_jump_ += (jump - typical_jump_) / n;
    }
  }
  before_previous_ = previous_;
  previous_ = value;
  previous_index_ = index;
  ++finite_run_;
}

bool ChannelHealth::IsInvalid(std::int64_t sample) const {
  for (const InvalidSpan& span : spans_) {
    if (sample >= span.first_sample && sample <= span.last_sample) return true;
  }
  return false;
}

}  // namespace drillkit::acquisition

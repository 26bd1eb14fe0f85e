#include "acquisition/depth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/settings_check.h"
#include "core/sums.h"

namespace drillkit::acquisition {

namespace {

// The rotary speed of a log without one: the bottom advances whatever it is.
constexpr double kUnknownRpm = std::numeric_limits<double>::quiet_NaN();

std::size_t SmoothingSamples(const DepthSettings& settings, double sample_rate_hz) {
  return std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(settings.smoothing_s * sample_rate_hz)));
}

// The samples sample(0), ..., sample(count - 1) into `out`.
template <typename Sample>
void Fill(std::size_t count, const DepthColumns& out, Sample sample) {
  for (std::size_t k = 0; k < count; ++k) {
    const DepthSample d = sample(k);
    out.bit_depth_ft[k] = d.bit_depth_ft;
    out.hole_depth_ft[k] = d.hole_depth_ft;
    (*out.on_bottom)[k] = d.on_bottom;
  }
}

}  // namespace

RunningMean::RunningMean(std::size_t samples)
    : window_(std::max<std::size_t>(1, samples)),
      per_full_window_(1.0 / static_cast<double>(window_.size())) {}

void RunningMean::Wrap() {
  next_ = 0;
  sum_ = SumOf(window_);
}

DepthTracker::DepthTracker(const RigFacts& rig, double sample_rate_hz, DepthSettings settings)
    : rig_(rig), settings_(settings), smoothing_(SmoothingSamples(settings, sample_rate_hz)) {
  state_.offset_ft = (rig.initial_rods - 1) * rig.rod_length_ft - rig.deck_height_ft;
  state_.rods = rig.initial_rods;
}

[[gnu::always_inline]] inline DepthSample DepthTracker::Step(State& s,
                                                             double raw_travel_ft,
                                                             double index) {
  DepthSample out;
  const double travel_ft = smoothing_.Add(raw_travel_ft);
  if (!std::isfinite(travel_ft)) {
    // No head position: hold what is known.
    out.bit_depth_ft = s.changing_rod ? s.rest_depth_ft : s.deepest_travel_ft + s.offset_ft;
    out.hole_depth_ft = s.hole_depth_ft;
    out.rods = s.rods;
    return out;
  }
  if (!s.started) {
    s.started = true;
    s.deepest_travel_ft = travel_ft;
    s.deepest_index = index;
    s.hole_depth_ft = std::max(0.0, travel_ft + s.offset_ft);
  }
  const double rod_change_rise_ft = settings_.rod_change_fraction * rig_.rod_length_ft;
  if (s.changing_rod) {
    s.highest_travel_ft = std::min(s.highest_travel_ft, travel_ft);
    if (travel_ft - s.highest_travel_ft > settings_.pickup_ft) {
      // Picked up the string with the new rod at its highest point.
      s.changing_rod = false;
      ++s.rods;
      s.offset_ft = s.rest_depth_ft - s.highest_travel_ft;
      s.deepest_travel_ft = travel_ft;
      s.deepest_index = index;
      rod_changes_.back().end_s = index;
      rod_changes_.back().rods_after = s.rods;
    }
  } else {
    if (travel_ft >= s.deepest_travel_ft) {
      s.deepest_travel_ft = travel_ft;
      s.deepest_index = index;
    } else if (s.deepest_travel_ft - travel_ft > rod_change_rise_ft) {
      s.changing_rod = true;
      s.highest_travel_ft = travel_ft;
      s.rest_depth_ft = std::max(s.hole_depth_ft, s.deepest_travel_ft + s.offset_ft);
      rod_changes_.push_back({s.deepest_index, index, s.rest_depth_ft, s.rods + 1});
    }
  }
  out.bit_depth_ft = s.changing_rod ? s.rest_depth_ft : travel_ft + s.offset_ft;
  s.hole_depth_ft = std::max(s.hole_depth_ft, out.bit_depth_ft);
  out.hole_depth_ft = s.hole_depth_ft;
  out.on_bottom = !s.changing_rod && out.bit_depth_ft >= 0.0 &&
                  out.bit_depth_ft >= s.hole_depth_ft - settings_.on_bottom_tolerance_ft;
  out.rods = s.rods;
  return out;
}

DepthSample DepthTracker::Add(double raw_travel_ft, double index) {
  return Step(state_, raw_travel_ft, index);
}

void DepthTracker::AddBlock(std::span<const double> head_travel_ft,
                            std::span<const double> index,
                            DepthColumns out) {
  State state = state_;
  Fill(head_travel_ft.size(), out,
       [&](std::size_t k) { return Step(state, head_travel_ft[k], index[k]); });
  state_ = state;
}

std::string DepthSourceText(DepthSource source) {
  switch (source) {
    case DepthSource::kHeadPosition:
      return "depth from the head position (rod changes and pull-backs told)";
    case DepthSource::kLoggedDepth:
      return "depth from the logger's own depth (pull-backs told; on bottom where it is at its "
             "deepest)";
    case DepthSource::kPenetrationRate:
      return "depth integrated from the logger's penetration rate (pull-backs cannot be told: "
             "on bottom wherever the rate is above zero)";
    case DepthSource::kNone:
      break;
  }
  return "no depth (no head position, bit depth, hole depth or penetration rate mapped)";
}

LoggedDepthTracker::LoggedDepthTracker(DepthSource source,
                                       double sample_rate_hz,
                                       DepthSettings settings)
    : source_(source),
      settings_(settings),
      smoothing_(source == DepthSource::kLoggedDepth ? SmoothingSamples(settings, sample_rate_hz)
                                                     : 1) {}

DepthSample LoggedDepthTracker::Add(double raw_value, double index, double rpm) {
  DepthSample out;
  const double value = smoothing_.Add(raw_value);
  if (source_ == DepthSource::kPenetrationRate) {
    const double dt_s = started_ ? index - last_index_ : 0.0;
    const bool drilling = std::isfinite(value) && value > 0.0;
    if (drilling && dt_s > 0.0) hole_depth_ft_ += value * dt_s / 3600.0;
    bit_depth_ft_ = hole_depth_ft_;
    out.on_bottom = drilling;
  } else if (std::isfinite(value)) {
    bit_depth_ft_ = value;
    if (!(rpm < settings_.min_rpm)) hole_depth_ft_ = std::max(hole_depth_ft_, value);
    out.on_bottom = value >= 0.0 && value >= hole_depth_ft_ - settings_.on_bottom_tolerance_ft;
  }
  started_ = started_ || std::isfinite(index);
  last_index_ = index;
  out.bit_depth_ft = bit_depth_ft_;
  out.hole_depth_ft = hole_depth_ft_;
  return out;
}

void LoggedDepthTracker::AddBlock(std::span<const double> value,
                                  std::span<const double> index,
                                  std::span<const double> rpm,
                                  DepthColumns out) {
  Fill(value.size(), out,
       [&](std::size_t k) { return Add(value[k], index[k], rpm.empty() ? kUnknownRpm : rpm[k]); });
}

void DepthSettings::Validate() const {
  SettingsCheck("depth")
      .Within(rod_change_fraction, 0.0, 1.0, "rod_change_fraction")
      .Positive(pickup_ft, "pickup_ft")
      .Positive(on_bottom_tolerance_ft, "on_bottom_tolerance_ft")
      .NonNegative(smoothing_s, "smoothing_s")
      .NonNegative(min_rpm, "min_rpm");
}

}  // namespace drillkit::acquisition

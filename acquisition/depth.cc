#include "acquisition/depth.h"

#include <algorithm>
#include <cmath>

#include "core/settings_check.h"

namespace drillkit::acquisition {

namespace {

std::size_t SmoothingSamples(const DepthSettings& settings, double sample_rate_hz) {
  return std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(settings.smoothing_s * sample_rate_hz)));
}

}  // namespace

RunningMean::RunningMean(std::size_t samples) : window_(std::max<std::size_t>(1, samples)) {}

double RunningMean::Add(double value) {
  if (!std::isfinite(value) || window_.size() == 1) return value;
  // The sum is recomputed whenever the window wraps so rounding does not accumulate over
  // hours.
  if (filled_ == window_.size()) sum_ -= window_[next_];
  window_[next_] = value;
  sum_ += value;
  filled_ = std::min(filled_ + 1, window_.size());
  if (++next_ == window_.size()) next_ = 0;
  if (next_ == 0) {
    sum_ = 0.0;
    for (const double v : window_) sum_ += v;
  }
  return sum_ / static_cast<double>(filled_);
}

DepthTracker::DepthTracker(const RigFacts& rig, double sample_rate_hz, DepthSettings settings)
    : rig_(rig),
      settings_(settings),
      smoothing_(SmoothingSamples(settings, sample_rate_hz)),
      offset_ft_((rig.initial_rods - 1) * rig.rod_length_ft - rig.deck_height_ft),
      rods_(rig.initial_rods) {}

DepthSample DepthTracker::Add(double raw_travel_ft, double index) {
  DepthSample out;
  const double travel_ft = smoothing_.Add(raw_travel_ft);
  if (!std::isfinite(travel_ft)) {
    // No head position: hold what is known.
    out.bit_depth_ft = changing_rod_ ? rest_depth_ft_ : deepest_travel_ft_ + offset_ft_;
    out.hole_depth_ft = hole_depth_ft_;
    out.rods = rods_;
    return out;
  }
  if (!started_) {
    started_ = true;
    deepest_travel_ft_ = travel_ft;
    deepest_index_ = index;
    hole_depth_ft_ = std::max(0.0, travel_ft + offset_ft_);
  }
  const double rod_change_rise_ft = settings_.rod_change_fraction * rig_.rod_length_ft;
  if (changing_rod_) {
    highest_travel_ft_ = std::min(highest_travel_ft_, travel_ft);
    if (travel_ft - highest_travel_ft_ > settings_.pickup_ft) {
      // Picked up the string with the new rod at its highest point.
      changing_rod_ = false;
      ++rods_;
      offset_ft_ = rest_depth_ft_ - highest_travel_ft_;
      deepest_travel_ft_ = travel_ft;
      deepest_index_ = index;
      rod_changes_.back().end_s = index;
      rod_changes_.back().rods_after = rods_;
    }
  } else {
    if (travel_ft >= deepest_travel_ft_) {
      deepest_travel_ft_ = travel_ft;
      deepest_index_ = index;
    } else if (deepest_travel_ft_ - travel_ft > rod_change_rise_ft) {
      changing_rod_ = true;
      highest_travel_ft_ = travel_ft;
      rest_depth_ft_ = std::max(hole_depth_ft_, deepest_travel_ft_ + offset_ft_);
      rod_changes_.push_back({deepest_index_, index, rest_depth_ft_, rods_ + 1});
    }
  }
  out.bit_depth_ft = changing_rod_ ? rest_depth_ft_ : travel_ft + offset_ft_;
  hole_depth_ft_ = std::max(hole_depth_ft_, out.bit_depth_ft);
  out.hole_depth_ft = hole_depth_ft_;
  out.on_bottom = !changing_rod_ && out.bit_depth_ft >= 0.0 &&
                  out.bit_depth_ft >= hole_depth_ft_ - settings_.on_bottom_tolerance_ft;
  out.rods = rods_;
  return out;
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

void DepthSettings::Validate() const {
  SettingsCheck("depth")
      .Within(rod_change_fraction, 0.0, 1.0, "rod_change_fraction")
      .Positive(pickup_ft, "pickup_ft")
      .Positive(on_bottom_tolerance_ft, "on_bottom_tolerance_ft")
      .NonNegative(smoothing_s, "smoothing_s")
      .NonNegative(min_rpm, "min_rpm");
}

}  // namespace drillkit::acquisition

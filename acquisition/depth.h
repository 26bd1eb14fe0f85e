#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "acquisition/channel_map.h"

namespace drillkit::acquisition {

// The bit turning slower than this is not drilling, wherever drillkit asks (the hole bottom of
// a logged depth, depth intervals, the fits' screen, states in air): table 4.1 B1's feed test
// turns it at a few hundredths of a rev/min, production rigs at 20 or more.
inline constexpr double kMinDrillingRpm = 5.0;

// A rod added to the string: the head travelled back up the mast while the bit rested.
struct RodChange {
  double start_s = 0.0;  // the head left the bottom of its travel
  double end_s = 0.0;    // the head picked up the string again
  double hole_depth_ft = 0.0;
  int rods_after = 0;
};

struct DepthSample {
  double bit_depth_ft = 0.0;   // below the collar; negative above ground
  double hole_depth_ft = 0.0;  // deepest the bit has been: never decreases
  bool on_bottom = false;      // the bit at the hole bottom (within the tolerance)
  int rods = 1;
};

struct DepthSettings {
  // A rise of the head by more than this fraction of a rod is a rod change, not a pull-back.
  double rod_change_fraction = 0.6;
  // The head must come down this far from its highest point to pick up the string again.
  double pickup_ft = 0.05;
  // The bit is on bottom within this of the hole depth (the head position's ripple, section
  // 5.1, is a few hundredths of a foot).
  double on_bottom_tolerance_ft = 0.05;
  // The head position is averaged over this long before use: the ripple of bit bounce
  // (three cones, a few Hz) and transducer noise would otherwise bias the running maximum
  // that is the hole depth. It delays the depth by half of it (0.25 s x R, 0.007 ft at
  // 100 ft/hr) and passes under a sixth of a 4 Hz ripple. 0 turns it off.
  double smoothing_s = 0.5;
  // A logged depth advances the hole bottom only with the bit turning at least this fast.
  double min_rpm = kMinDrillingRpm;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// The running mean of the last `samples` finite values (a boxcar), as the depth trackers
// smooth their input before taking its running maximum.
class RunningMean {
 public:
  explicit RunningMean(std::size_t samples);
  // The mean including `value`; a non-finite value is returned as it is and not added.
  double Add(double value) {
    if (!std::isfinite(value) || window_.size() == 1) return value;
    // The change is added, not the value and then the one it replaces: one addition per
    // sample waits on the last.
    const double replaced = filled_ == window_.size() ? window_[next_] : 0.0;
    window_[next_] = value;
    sum_ += value - replaced;
    filled_ = std::min(filled_ + 1, window_.size());
    if (++next_ == window_.size()) Wrap();
    return filled_ == window_.size() ? sum_ * per_full_window_
                                     : sum_ / static_cast<double>(filled_);
  }

 private:
  // Back to the window's start, the sum recomputed so rounding does not accumulate over hours.
  void Wrap();

  std::vector<double> window_;  // ring buffer of the last values
  double per_full_window_;      // 1 / the window's length
  std::size_t next_ = 0;
  std::size_t filled_ = 0;
  double sum_ = 0.0;
};

// Where a tracker's block form writes: one value per sample of the block, from its first.
struct DepthColumns {
  std::span<double> bit_depth_ft;
  std::span<double> hole_depth_ft;
  std::vector<bool>* on_bottom;
};

// Hole depth from the head position (section 4.2, Depth): the string potentiometer gives the
// head's travel down the mast; bit depth = travel + offset, where the offset starts at
// (initial rods - 1) rod length - deck height and is re-anchored at every rod change, so bit
// depth is continuous through them. While the head rises by less than a rod fraction the
// bit rises with it (a pull-back); once the rise passes it, the rise is a rod change: the
// bit rests at the hole bottom until the head comes down again with a new rod. Streaming,
// one sample at a time.
class DepthTracker {
 public:
  // `sample_rate_hz` sizes the smoothing window (0: a depth-indexed log, no smoothing).
  DepthTracker(const RigFacts& rig, double sample_rate_hz, DepthSettings settings = {});

  DepthSample Add(double head_travel_ft, double index);
  // Add over a block's samples, in one call: the same samples.
  void AddBlock(std::span<const double> head_travel_ft,
                std::span<const double> index,
                DepthColumns out);
  const std::vector<RodChange>& rod_changes() const { return rod_changes_; }

 private:
  // What the tracker knows between samples.
  struct State {
    double offset_ft = 0.0;
    int rods = 1;
    bool started = false;
    bool changing_rod = false;
    double deepest_travel_ft = 0.0;  // head travel at the deepest point since the last change
    double deepest_index = 0.0;
    double highest_travel_ft = 0.0;  // during a rod change
    double hole_depth_ft = 0.0;
    double rest_depth_ft = 0.0;  // where the bit rests during a rod change
  };
  // One sample on `state`: Add's and AddBlock's, the block's state held apart from the
  // tracker's so that it stays in registers.
  DepthSample Step(State& state, double raw_travel_ft, double index);

  RigFacts rig_;
  DepthSettings settings_;
  RunningMean smoothing_;
  State state_;
  std::vector<RodChange> rod_changes_;
};

// Where a reader's depth comes from, best first: the head position (DepthTracker), a
// logger's own bit or hole depth, its penetration rate integrated over time, or nothing.
enum class DepthSource { kNone, kHeadPosition, kLoggedDepth, kPenetrationRate };

// What a user is told about a depth source: where the depth comes from and what of the
// bit's movement can and cannot be told from it.
std::string DepthSourceText(DepthSource source);

// Hole depth from what another rig's logger wrote, one sample at a time. A logged depth
// (calibrated to ft below the collar, positive downward) is the bit's: the hole depth is its
// running maximum and the bit is on bottom within the tolerance of it, so pull-backs are
// told; a rod change leaves the bit where it is and needs no telling. It is smoothed as the
// head position is before its running maximum is taken. The bottom advances
// only while the bit turns (rpm at least min_rpm, or rpm unknown): a sampler driven below the
// bit without rotation (a standard penetration test) is not the hole the bit drills, which
// is then drilled through. A penetration rate (ft/hr) is integrated over the time index
// where it is above zero, which is where the bit is taken to be on bottom: pull-backs cannot
// be told from it.
class LoggedDepthTracker {
 public:
  // `sample_rate_hz` sizes the smoothing of a logged depth, as DepthTracker's.
  LoggedDepthTracker(DepthSource source, double sample_rate_hz, DepthSettings settings = {});

  DepthSample Add(double value, double index, double rpm);
  // Add over a block's samples, in one call; `rpm` empty where the rotary speed is unknown.
  void AddBlock(std::span<const double> value,
                std::span<const double> index,
                std::span<const double> rpm,
                DepthColumns out);

 private:
  DepthSource source_;
  DepthSettings settings_;
  RunningMean smoothing_;
  bool started_ = false;
  double last_index_ = 0.0;
  double bit_depth_ft_ = 0.0;
  double hole_depth_ft_ = 0.0;
};

}  // namespace drillkit::acquisition

#include "sim/run_summary.h"

#include <algorithm>
#include <cmath>

#include "core/settings_check.h"

namespace drillkit::sim {
namespace {

double PeakToPeak(const std::vector<Sample>& samples, std::size_t begin, std::size_t end) {
  if (begin >= end) return 0.0;
  const auto [low, high] = std::minmax_element(
      samples.begin() + static_cast<long>(begin), samples.begin() + static_cast<long>(end),
      [](const Sample& a, const Sample& b) { return a.feed_psi < b.feed_psi; });
  return high->feed_psi - low->feed_psi;
}

// Mean peak-to-peak feed of consecutive windows of `window_s` in [begin, end).
double Swing(const std::vector<Sample>& samples,
             std::size_t begin,
             std::size_t end,
             double window_s) {
  if (begin >= end) return 0.0;
  double total = 0.0;
  int windows = 0;
  std::size_t start = begin;
  while (start < end) {
    std::size_t stop = start;
    while (stop < end && samples[stop].time_s < samples[start].time_s + window_s) ++stop;
    const bool full =
        stop < end || samples[end - 1].time_s - samples[start].time_s >= 0.95 * window_s;
    if (full || windows == 0) {
      total += PeakToPeak(samples, start, stop);
      ++windows;
    }
    start = stop;
  }
  return total / windows;
}

}  // namespace

const char* OscillationName(Oscillation oscillation) {
  switch (oscillation) {
    case Oscillation::kNone:
      return "none";
    case Oscillation::kDecaying:
      return "decaying";
    case Oscillation::kSustained:
      return "sustained";
    case Oscillation::kGrowing:
      return "growing";
  }
  return "none";
}

RunSummary Summarize(const SimulationResult& result,
                     const model::Strata& strata,
                     const SummarySettings& settings) {
  settings.Validate();
  RunSummary summary;
  summary.reached_stop_depth = result.reached_stop_depth;
  summary.end_time_s = result.end_time_s;
  summary.end_depth_ft = result.end_depth_ft;
  summary.switches = result.switches;
  summary.rock_changes = result.rock_changes;
  const auto& samples = result.samples;
  std::size_t begin = 0;
  while (begin < samples.size()) {
    std::size_t end = begin;
    while (end < samples.size() && samples[end].layer == samples[begin].layer) ++end;
    const model::Layer& layer = strata.layers()[samples[begin].layer];
    LayerSummary s;
    s.rock_id = layer.rock_id;
    s.top_ft = layer.top_ft;
    s.bottom_ft = layer.bottom_ft;
    s.enter_time_s = samples[begin].time_s;
    s.exit_time_s = samples[end - 1].time_s;
    for (std::size_t i = begin; i < end; ++i) {
      if (samples[i].rn_in_per_rev > s.peak_rn_in_per_rev) {
        s.peak_rn_in_per_rev = samples[i].rn_in_per_rev;
        s.peak_rn_depth_ft = samples[i].depth_ft;
      }
    }
    const double span_s = s.exit_time_s - s.enter_time_s;
    const double judged_from_s = s.enter_time_s + settings.transient_fraction * span_s;
    const double third_s = (s.exit_time_s - judged_from_s) / 3.0;
    const auto first_at = [&](double time_s) {
      std::size_t i = begin;
      while (i < end && samples[i].time_s < time_s) ++i;
      return i;
    };
    const std::size_t first_third = first_at(judged_from_s);
    const std::size_t first_third_end = first_at(judged_from_s + third_s);
    const std::size_t last_third = first_at(s.exit_time_s - third_s);
    const std::size_t count = end - last_third;
    for (std::size_t i = last_third; i < end; ++i) {
      s.settled_rn_in_per_rev += samples[i].rn_in_per_rev / static_cast<double>(count);
      s.settled_feed_psi += samples[i].feed_psi / static_cast<double>(count);
      s.settled_rot_psi += samples[i].rot_psi / static_cast<double>(count);
      if (samples[i].mode == Mode::kRotationPressure) {
        s.prot_mode_fraction += 1.0 / static_cast<double>(count);
      }
    }
    s.feed_ptp_psi = Swing(samples, last_third, end, settings.window_s);
    s.first_feed_ptp_psi = Swing(samples, first_third, first_third_end, settings.window_s);
    if (s.feed_ptp_psi >= settings.steady_feed_ptp_psi) {
      if (s.feed_ptp_psi > settings.growth_ratio * s.first_feed_ptp_psi) {
        s.oscillation = Oscillation::kGrowing;
      } else if (s.feed_ptp_psi < settings.decay_ratio * s.first_feed_ptp_psi) {
        s.oscillation = Oscillation::kDecaying;
      } else {
        s.oscillation = Oscillation::kSustained;
      }
    }
    summary.layers.push_back(s);
    begin = end;
  }
  return summary;
}

void SummarySettings::Validate() const {
  SettingsCheck("summary")
      .That(std::isfinite(transient_fraction) && transient_fraction >= 0.0 &&
                transient_fraction < 1.0,
            "transient_fraction", "a fraction from 0, below 1")
      .Positive(window_s, "window_s")
      .Positive(steady_feed_ptp_psi, "steady_feed_ptp_psi")
      .That(std::isfinite(growth_ratio) && growth_ratio > 1.0, "growth_ratio", "a ratio above 1")
      .That(std::isfinite(decay_ratio) && decay_ratio > 0.0 && decay_ratio < 1.0, "decay_ratio",
            "a ratio between 0 and 1");
}

}  // namespace drillkit::sim

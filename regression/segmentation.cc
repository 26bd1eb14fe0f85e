#include "regression/segmentation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/settings_check.h"

namespace drillkit::regression {
namespace {

std::string Seconds(double t) {
  std::ostringstream text;
  text.precision(1);
  text << std::fixed << t << " s";
  return text.str();
}

// A stretch of steady levels: the set-points (or the measured W and N's 1 s means) held,
// the bit on bottom (or, for the friction line, off it) throughout.
struct Plateau {
  double start_s, end_s, feed, speed;
  std::string why;
};

// Walks the series; a plateau ends at a step of either level or when the bit crosses the
// bottom. A plateau's level is the mean of its levels from 2 s after its start (the actuators
// have settled by then), so a level caught part way through a response cannot mislead it.
std::vector<Plateau> FindPlateaus(const AnalysisSeries& series,
                                  const SegmentationSettings& s,
                                  bool on_bottom,
                                  SegmentationReport& report) {
  const auto& rows = series.rows;
  const int feed_sp = series.OtherColumn(acquisition::Quantity::kFeedSetpoint);
  const int speed_sp = series.OtherColumn(acquisition::Quantity::kRotarySpeedSetpoint);
  report.used_feed_setpoint = feed_sp >= 0;
  report.used_speed_setpoint = speed_sp >= 0;
  const std::size_t window = static_cast<std::size_t>(std::max(1.0, std::round(series.rate_hz)));
  // The level each detector follows: the set-point, or the measured value's 1 s mean.
  const auto level = [&](std::size_t k, bool feed) {
    const int sp = feed ? feed_sp : speed_sp;
    if (sp >= 0) return series.Other(k, sp);
    double sum = 0.0;
    const std::size_t from = k + 1 >= window ? k + 1 - window : 0;
    for (std::size_t j = from; j <= k; ++j) sum += feed ? rows[j].feed_psi : rows[j].rpm;
    return sum / static_cast<double>(k + 1 - from);
  };
  const char* leaving = on_bottom ? "the bit leaving the bottom" : "the bit reaching the bottom";
  const double settle_s = 2.0;
  std::size_t start = 0;
  double feed_sum = 0.0, speed_sum = 0.0;
  std::size_t level_count = 0;
  std::vector<Plateau> plateaus;
  const auto close = [&](std::size_t end, const std::string& why) {
    if (end <= start) return;
    const double n = static_cast<double>(std::max<std::size_t>(level_count, 1));
    plateaus.push_back({rows[start].time_s, rows[end].time_s, feed_sum / n, speed_sum / n, why});
  };
  const auto begin_plateau = [&](std::size_t at) {
    start = at;
    feed_sum = speed_sum = 0.0;
    level_count = 0;
  };
  for (std::size_t k = 1; k < rows.size(); ++k) {
    if (rows[k].on_bottom != on_bottom) {
      if (rows[k - 1].on_bottom == on_bottom) close(k - 1, leaving);
      begin_plateau(k);
      continue;
    }
    if (rows[k - 1].on_bottom != on_bottom) {
      begin_plateau(k);
      continue;
    }
    if (rows[k].time_s - rows[start].time_s < settle_s) continue;
    const double feed = level(k, true);
    const double speed = level(k, false);
    if (level_count >= window) {
      const double feed_level = feed_sum / static_cast<double>(level_count);
      const double speed_level = speed_sum / static_cast<double>(level_count);
      const bool feed_step = std::abs(feed - feed_level) > s.feed_step_psi;
      const bool speed_step = std::abs(speed - speed_level) > s.speed_step_rpm;
      if (feed_step || speed_step) {
        // A measured level crosses the threshold part way through its response (and its
        // 1 s mean lags): the step began where the value left the level it held just
        // before (the second ending 2 s before the detection: a long plateau's mean may
        // have drifted from it, with the droop of eq 6.3 in a new rock), at the last sample
        // within a tenth of the threshold.
        std::size_t step_at = k;
        const bool measured = feed_step ? feed_sp < 0 : speed_sp < 0;
        const auto value = [&](std::size_t j) {
          return feed_step ? rows[j].feed_psi : rows[j].rpm;
        };
        double old_level = feed_step ? feed_level : speed_level;
        if (k >= start + 3 * window) {
          old_level = 0.0;
          for (std::size_t j = k - 3 * window; j < k - 2 * window; ++j) old_level += value(j);
          old_level /= static_cast<double>(window);
        }
        const double threshold = 0.1 * (feed_step ? s.feed_step_psi : s.speed_step_rpm);
        while (measured && step_at > start + 1) {
          if (std::abs(value(step_at - 1) - old_level) <= threshold) break;
          --step_at;
        }
        close(step_at - 1, feed_step ? "a feed step" : "a speed step");
        begin_plateau(step_at);
        continue;
      }
    }
    feed_sum += feed;
    speed_sum += speed;
    ++level_count;
  }
  if (!rows.empty() && rows.back().on_bottom == on_bottom)
    close(rows.size() - 1, "the end of the record");
  return plateaus;
}

}  // namespace

SegmentationReport FindStates(const AnalysisSeries& series, const SegmentationSettings& s) {
  s.Validate();
  SegmentationReport report;
  const std::vector<Plateau> plateaus = FindPlateaus(series, s, true, report);

  // A state of a test changes one variable from the state before it. A plateau that
  // changes both (or follows no plateau) starts a test only if the next plateau holds one
  // of its levels and steps the other; otherwise it is normal drilling.
  const auto changed = [&](const Plateau& a, const Plateau& b, bool feed) {
    return feed ? std::abs(a.feed - b.feed) > s.feed_step_psi
                : std::abs(a.speed - b.speed) > s.speed_step_rpm;
  };
  const auto length_ok = [&](const Plateau& p) {
    const double length = p.end_s - p.start_s;
    return length >= s.min_state_s && length <= s.max_state_s;
  };
  int test = 0;
  bool in_test = false;
  for (std::size_t i = 0; i < plateaus.size(); ++i) {
    const Plateau& p = plateaus[i];
    const std::string span = Seconds(p.start_s) + " to " + Seconds(p.end_s);
    if (!length_ok(p)) {
      report.decisions.push_back("not a state: " + span + " (" + Seconds(p.end_s - p.start_s) +
                                 ", outside " + Seconds(s.min_state_s) + " to " +
                                 Seconds(s.max_state_s) + "), ended by " + p.why);
      in_test = false;
      continue;
    }
    const bool has_previous = in_test && i > 0;
    const bool feed_changed = has_previous && changed(p, plateaus[i - 1], true);
    const bool speed_changed = has_previous && changed(p, plateaus[i - 1], false);
    const bool one_changed = has_previous && feed_changed != speed_changed;
    if (!one_changed) {
      // Candidate start of a test: the next plateau must step exactly one variable from it.
      const bool confirmed =
          i + 1 < plateaus.size() && length_ok(plateaus[i + 1]) &&
          (changed(plateaus[i + 1], p, true) != changed(plateaus[i + 1], p, false));
      if (!confirmed) {
        report.decisions.push_back(
            "not a state: " + span +
            " (both set-points differ from its neighbours: normal drilling)");
        in_test = false;
        continue;
      }
      ++test;
      in_test = true;
    }
    std::string stepped;
    if (one_changed) {
      stepped = feed_changed ? "feed" : "speed";
    } else {
      const Plateau& next = plateaus[i + 1];
      stepped = changed(next, p, true) ? "feed" : "speed";  // the variable this test steps
    }
    report.states.push_back(
        {test, stepped, p.start_s, p.end_s, p.start_s + s.transient_s, p.end_s - s.tail_s});
    report.decisions.push_back("state " + std::to_string(report.states.size()) + " of test " +
                               std::to_string(test) + " (" + stepped + " step): " + span +
                               ", ended by " + p.why);
  }
  return report;
}

std::vector<Observation> Observe(const AnalysisSeries& series,
                                 const std::vector<State>& states,
                                 const model::Strata& strata) {
  const SeriesSampler sampler(series);
  std::vector<Observation> out;
  for (const State& state : states) {
    ObservationAccumulator window;
    for (std::size_t m = series.FirstRowFrom(state.steady_from_s);
         m < series.rows.size() && series.rows[m].time_s <= state.steady_to_s; ++m) {
      window.Add(sampler.Sample(m));
    }
    out.push_back(window.Finish(state, strata));
  }
  return out;
}

SegmentationReport FindAirStates(const AnalysisSeries& series, const SegmentationSettings& s) {
  s.Validate();
  SegmentationReport report;
  for (const Plateau& p : FindPlateaus(series, s, false, report)) {
    const std::string span = Seconds(p.start_s) + " to " + Seconds(p.end_s);
    if (p.end_s - p.start_s < s.air_min_state_s) {
      report.decisions.push_back("not an in-air state: " + span + " (shorter than " +
                                 Seconds(s.air_min_state_s) + "), ended by " + p.why);
      continue;
    }
    if (p.speed < s.air_min_rpm) {
      report.decisions.push_back("not an in-air state: " + span + " (the bit not turning)");
      continue;
    }
    report.states.push_back(
        {0, "speed", p.start_s, p.end_s, p.start_s + s.air_transient_s, p.end_s - s.air_tail_s});
    report.decisions.push_back("in-air state " + std::to_string(report.states.size()) + ": " +
                               span + ", ended by " + p.why);
  }
  return report;
}

void SegmentationSettings::Validate() const {
  SettingsCheck("segmentation")
      .Positive(min_state_s, "min_state_s")
      .That(std::isfinite(max_state_s) && max_state_s >= min_state_s, "max_state_s",
            "at least min_state_s")
      .NonNegative(transient_s, "transient_s")
      .NonNegative(tail_s, "tail_s")
      .That(std::isfinite(transient_s + tail_s) && transient_s + tail_s < min_state_s,
            "transient_s", "with tail_s less than min_state_s, leaving a steady window")
      .Positive(feed_step_psi, "feed_step_psi")
      .Positive(speed_step_rpm, "speed_step_rpm")
      .Positive(air_min_state_s, "air_min_state_s")
      .NonNegative(air_min_rpm, "air_min_rpm")
      .NonNegative(air_transient_s, "air_transient_s")
      .NonNegative(air_tail_s, "air_tail_s");
}

}  // namespace drillkit::regression

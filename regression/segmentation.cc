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

// How far back from a step's detection its start is looked for.
constexpr double kLookBackS = 100.0;

// The last rows of a series, by their index in it.
class RowWindow {
 public:
  void Begin(std::size_t width, std::size_t capacity) {
    width_ = width;
    capacity_ = capacity;
    rows_.assign(capacity, SeriesRow{});
    others_.assign(capacity * width, 0.0);
  }
  std::size_t end() const { return end_; }  // one past the newest row
  std::size_t first() const { return end_ > capacity_ ? end_ - capacity_ : 0; }
  bool full() const { return end_ >= capacity_; }
  const SeriesRow& Row(std::size_t k) const { return rows_[k % capacity_]; }
  std::span<const double> Others(std::size_t k) const {
    return std::span<const double>(others_).subspan((k % capacity_) * width_, width_);
  }
  void Push(const SeriesRow& row, std::span<const double> others) {
    const std::size_t slot = end_++ % capacity_;
    rows_[slot] = row;
    std::copy(others.begin(), others.end(), others_.begin() + static_cast<long>(slot * width_));
  }

 private:
  std::size_t width_ = 0, capacity_ = 1, end_ = 0;
  std::vector<SeriesRow> rows_;
  std::vector<double> others_;
};

// A stretch of steady levels: the set-points (or the measured W and N's 1 s means) held,
// the bit on bottom (or, for the friction line, off it) throughout; and its steady window's
// samples averaged.
struct Plateau {
  double start_s, end_s, feed, speed;
  std::string why;
  ObservationAccumulator steady;
};

// Walks the series row by row; a plateau ends at a step of either level or when the bit
// crosses the bottom. A plateau's level is the mean of its levels from 2 s after its start
// (the actuators have settled by then), so a level caught part way through a response cannot
// mislead it. Its steady window, [start + transient_s, end - tail_s], takes each row as it
// leaves the window of rows, and the rest from the window once the plateau ends.
class PlateauFinder {
 public:
  PlateauFinder(const SegmentationSettings& s, bool on_bottom, double transient_s, double tail_s)
      : s_(s), on_bottom_(on_bottom), transient_s_(transient_s), tail_s_(tail_s) {}

  void Begin(const SeriesLayout& layout, SegmentationReport& report) {
    feed_sp_ = layout.OtherColumn(acquisition::Quantity::kFeedSetpoint);
    speed_sp_ = layout.OtherColumn(acquisition::Quantity::kRotarySpeedSetpoint);
    report.used_feed_setpoint = feed_sp_ >= 0;
    report.used_speed_setpoint = speed_sp_ >= 0;
    window_ = static_cast<std::size_t>(std::max(1.0, std::round(layout.rate_hz)));
    look_back_ = static_cast<std::size_t>(std::ceil(kLookBackS * layout.rate_hz));
  }

  // Row k, the newest of `rows`.
  void Add(const RowWindow& rows, const SeriesSampler& sampler, std::size_t k) {
    if (k == 0) {
      BeginPlateau(rows, 0);
      return;
    }
    const SeriesRow& row = rows.Row(k);
    const bool before = rows.Row(k - 1).on_bottom;
    if (row.on_bottom != on_bottom_) {
      if (before == on_bottom_) Close(rows, sampler, k - 1, leaving());
      BeginPlateau(rows, k);
      return;
    }
    if (before != on_bottom_) {
      BeginPlateau(rows, k);
      return;
    }
    const double settle_s = 2.0;
    if (row.time_s - start_s_ < settle_s) return;
    const double feed = Level(rows, k, true);
    const double speed = Level(rows, k, false);
    if (level_count_ >= window_) {
      const double feed_level = feed_sum_ / static_cast<double>(level_count_);
      const double speed_level = speed_sum_ / static_cast<double>(level_count_);
      const bool feed_step = std::abs(feed - feed_level) > s_.feed_step_psi;
      const bool speed_step = std::abs(speed - speed_level) > s_.speed_step_rpm;
      if (feed_step || speed_step) {
        // A measured level crosses the threshold part way through its response (and its
        // 1 s mean lags): the step began where the value left the level it held just
        // before (the second ending 2 s before the detection: a long plateau's mean may
        // have drifted from it, with the droop of eq 6.3 in a new rock), at the last sample
        // within a tenth of the threshold, looked for back to kLookBackS.
        std::size_t step_at = k;
        const bool measured = feed_step ? feed_sp_ < 0 : speed_sp_ < 0;
        const auto value = [&](std::size_t j) {
          return feed_step ? rows.Row(j).feed_psi : rows.Row(j).rpm;
        };
        double old_level = feed_step ? feed_level : speed_level;
        if (k >= start_ + 3 * window_) {
          old_level = 0.0;
          for (std::size_t j = k - 3 * window_; j < k - 2 * window_; ++j) old_level += value(j);
          old_level /= static_cast<double>(window_);
        }
        const double threshold = 0.1 * (feed_step ? s_.feed_step_psi : s_.speed_step_rpm);
        const std::size_t floor = std::max(start_ + 1, k > look_back_ ? k - look_back_ : 0);
        while (measured && step_at > floor) {
          if (std::abs(value(step_at - 1) - old_level) <= threshold) break;
          --step_at;
        }
        Close(rows, sampler, step_at - 1, feed_step ? "a feed step" : "a speed step");
        BeginPlateau(rows, step_at);
        return;
      }
    }
    feed_sum_ += feed;
    speed_sum_ += speed;
    ++level_count_;
  }

  // Row k about to leave `rows`: into the open plateau's steady window once past its
  // transient (it is before every end the plateau can have).
  void Leave(const RowWindow& rows, const SeriesSampler& sampler, std::size_t k) {
    if (k < next_steady_ || rows.Row(k).time_s < start_s_ + transient_s_) return;
    steady_.Add(sampler.Sample(rows.Row(k), rows.Others(k)));
    next_steady_ = k + 1;
  }

  void End(const RowWindow& rows, const SeriesSampler& sampler) {
    if (rows.end() > 0 && rows.Row(rows.end() - 1).on_bottom == on_bottom_)
      Close(rows, sampler, rows.end() - 1, "the end of the record");
  }

  std::vector<Plateau> plateaus;

 private:
  const char* leaving() const {
    return on_bottom_ ? "the bit leaving the bottom" : "the bit reaching the bottom";
  }

  // The level each detector follows: the set-point, or the measured value's 1 s mean.
  double Level(const RowWindow& rows, std::size_t k, bool feed) const {
    const int sp = feed ? feed_sp_ : speed_sp_;
    if (sp >= 0) return rows.Others(k)[static_cast<std::size_t>(sp)];
    double sum = 0.0;
    const std::size_t from = k + 1 >= window_ ? k + 1 - window_ : 0;
    for (std::size_t j = from; j <= k; ++j) sum += feed ? rows.Row(j).feed_psi : rows.Row(j).rpm;
    return sum / static_cast<double>(k + 1 - from);
  }

  void BeginPlateau(const RowWindow& rows, std::size_t at) {
    start_ = at;
    start_s_ = rows.Row(at).time_s;
    feed_sum_ = speed_sum_ = 0.0;
    level_count_ = 0;
    steady_ = ObservationAccumulator();
    next_steady_ = at;
  }

  void Close(const RowWindow& rows,
             const SeriesSampler& sampler,
             std::size_t end,
             const std::string& why) {
    if (end <= start_) return;
    const double n = static_cast<double>(std::max<std::size_t>(level_count_, 1));
    const double end_s = rows.Row(end).time_s;
    for (std::size_t j = std::max(next_steady_, rows.first()); j <= end; ++j) {
      const double t = rows.Row(j).time_s;
      if (t < start_s_ + transient_s_) continue;
      if (t > end_s - tail_s_) break;
      steady_.Add(sampler.Sample(rows.Row(j), rows.Others(j)));
    }
    plateaus.push_back({start_s_, end_s, feed_sum_ / n, speed_sum_ / n, why, steady_});
  }

  const SegmentationSettings& s_;
  bool on_bottom_;
  double transient_s_, tail_s_;
  int feed_sp_ = -1, speed_sp_ = -1;
  std::size_t window_ = 10, look_back_ = 1000;
  std::size_t start_ = 0;
  double start_s_ = 0.0;
  double feed_sum_ = 0.0, speed_sum_ = 0.0;
  std::size_t level_count_ = 0;
  ObservationAccumulator steady_;
  std::size_t next_steady_ = 0;  // the first row not yet in steady_
};

// A state of a test changes one variable from the state before it. A plateau that changes
// both (or follows no plateau) starts a test only if the next plateau holds one of its
// levels and steps the other; otherwise it is normal drilling. Returns each state's plateau.
std::vector<std::size_t> DecideStates(const std::vector<Plateau>& plateaus,
                                      const SegmentationSettings& s,
                                      SegmentationReport& report) {
  const auto changed = [&](const Plateau& a, const Plateau& b, bool feed) {
    return feed ? std::abs(a.feed - b.feed) > s.feed_step_psi
                : std::abs(a.speed - b.speed) > s.speed_step_rpm;
  };
  const auto length_ok = [&](const Plateau& p) {
    const double length = p.end_s - p.start_s;
    return length >= s.min_state_s && length <= s.max_state_s;
  };
  std::vector<std::size_t> chosen;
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
    chosen.push_back(i);
  }
  return chosen;
}

std::vector<std::size_t> DecideAirStates(const std::vector<Plateau>& plateaus,
                                         const SegmentationSettings& s,
                                         SegmentationReport& report) {
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < plateaus.size(); ++i) {
    const Plateau& p = plateaus[i];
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
    chosen.push_back(i);
  }
  return chosen;
}

// A series held whole through `observer`.
void ObserveWhole(const AnalysisSeries& series, LogObserver& observer) {
  observer.Begin(series);
  observer.Take(series.rows, series.others);
  observer.End();
}

}  // namespace

struct LogObserver::Impl {
  Impl(std::optional<DepthIntervalSettings> depth, const SegmentationSettings& s)
      : settings(s),
        by_depth(std::move(depth)),
        air(settings, false, settings.air_transient_s, settings.air_tail_s),
        bottom(settings, true, settings.transient_s, settings.tail_s) {
    settings.Validate();
    if (by_depth) intervals.emplace(*by_depth);
  }

  SegmentationSettings settings;
  std::optional<DepthIntervalSettings> by_depth;
  std::optional<SeriesSampler> sampler;
  std::size_t width = 0;
  RowWindow rows;
  PlateauFinder air, bottom;
  std::optional<DepthIntervals> intervals;
  SegmentationReport states, air_states;
  std::vector<std::size_t> state_plateaus, air_plateaus;
};

LogObserver::LogObserver(std::optional<DepthIntervalSettings> by_depth,
                         const SegmentationSettings& settings)
    : impl_(std::make_unique<Impl>(std::move(by_depth), settings)) {}

LogObserver::~LogObserver() = default;

void LogObserver::Begin(const SeriesLayout& layout) {
  Impl& d = *impl_;
  d.sampler.emplace(layout);
  // A row leaves the window at least the longest tail and a second (and three rows) before
  // the earliest end a plateau still open can be given.
  const double tail_s = std::max(d.settings.tail_s, d.settings.air_tail_s);
  d.width = layout.other_names.size();
  d.rows.Begin(d.width, static_cast<std::size_t>(std::ceil(kLookBackS * layout.rate_hz) +
                                                 std::ceil((tail_s + 1.0) * layout.rate_hz)) +
                            3);
  d.air.Begin(layout, d.air_states);
  d.bottom.Begin(layout, d.states);
}

void LogObserver::Take(std::span<const SeriesRow> rows, std::span<const double> others) {
  Impl& d = *impl_;
  for (std::size_t m = 0; m < rows.size(); ++m) {
    const auto these = others.subspan(m * d.width, d.width);
    if (d.intervals) d.intervals->AddRow(rows[m], d.sampler->Sample(rows[m], these));
    if (d.rows.full()) {
      d.air.Leave(d.rows, *d.sampler, d.rows.first());
      if (!d.by_depth) d.bottom.Leave(d.rows, *d.sampler, d.rows.first());
    }
    d.rows.Push(rows[m], these);
    d.air.Add(d.rows, *d.sampler, d.rows.end() - 1);
    if (!d.by_depth) d.bottom.Add(d.rows, *d.sampler, d.rows.end() - 1);
  }
}

void LogObserver::End() {
  Impl& d = *impl_;
  d.air.End(d.rows, *d.sampler);
  d.air_plateaus = DecideAirStates(d.air.plateaus, d.settings, d.air_states);
  if (!d.by_depth) {
    d.bottom.End(d.rows, *d.sampler);
    d.state_plateaus = DecideStates(d.bottom.plateaus, d.settings, d.states);
  }
}

const SegmentationReport& LogObserver::states() const {
  return impl_->states;
}
const SegmentationReport& LogObserver::air_states() const {
  return impl_->air_states;
}

std::vector<Observation> LogObserver::AirObservations(const model::Strata& strata) const {
  std::vector<Observation> out;
  for (std::size_t i = 0; i < impl_->air_plateaus.size(); ++i) {
    out.push_back(impl_->air.plateaus[impl_->air_plateaus[i]].steady.Finish(
        impl_->air_states.states[i], strata, std::nullopt));
  }
  return out;
}

std::vector<Observation> LogObserver::Observations(
    const model::Strata& strata, const std::optional<model::RotationFriction>& friction) const {
  if (impl_->intervals) return impl_->intervals->Finish(strata, friction);
  std::vector<Observation> out;
  for (std::size_t i = 0; i < impl_->state_plateaus.size(); ++i) {
    out.push_back(impl_->bottom.plateaus[impl_->state_plateaus[i]].steady.Finish(
        impl_->states.states[i], strata, friction));
  }
  return out;
}

SegmentationReport FindStates(const AnalysisSeries& series, const SegmentationSettings& s) {
  LogObserver observer(std::nullopt, s);
  ObserveWhole(series, observer);
  return observer.states();
}

SegmentationReport FindAirStates(const AnalysisSeries& series, const SegmentationSettings& s) {
  LogObserver observer(std::nullopt, s);
  ObserveWhole(series, observer);
  return observer.air_states();
}

std::vector<Observation> Observe(const AnalysisSeries& series,
                                 const std::vector<State>& states,
                                 const model::Strata& strata,
                                 const std::optional<model::RotationFriction>& friction) {
  const SeriesSampler sampler(series);
  std::vector<Observation> out;
  for (const State& state : states) {
    ObservationAccumulator window;
    for (std::size_t m = series.FirstRowFrom(state.steady_from_s);
         m < series.rows.size() && series.rows[m].time_s <= state.steady_to_s; ++m) {
      window.Add(sampler.Sample(series.rows[m], series.OthersOf(m)));
    }
    out.push_back(window.Finish(state, strata, friction));
  }
  return out;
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

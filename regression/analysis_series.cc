#include "regression/analysis_series.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.h"
#include "core/number_format.h"
#include "core/settings_check.h"
#include "core/sums.h"
#include "filters/fir.h"
#include "filters/multichannel_decimator.h"
#include "filters/resampler.h"
#include "filters/response.h"
#include "filters/zero_phase.h"

namespace drillkit::regression {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A 30 s state holds six samples at this rate: fewer cannot be averaged into one.
constexpr double kLowestRateHz = 0.2;
// The 2-pole Butterworth anti-alias filter's step response stays within 1 % of its level
// after 4.6 / (zeta omega_c) = 1.04 periods of its cut-off; this many are allowed.
constexpr double kSettleCycles = 2.0;

// Whether every value is finite: x * 0 is 0 for a finite x and NaN for an infinite or NaN
// one, so their sum is 0 only when every x is finite. std::all_of would compare one value
// at a time; the sum's four running sums are vectorised.
bool AllFinite(std::span<const double> values) {
  return SumOf(values, [](double x) { return x * 0.0; }) == 0.0;
}

}  // namespace

std::vector<std::string> StreamSeries(acquisition::RecordingReader& reader,
                                      const std::string& map_path,
                                      const SeriesSettings& settings,
                                      SeriesConsumer& consumer,
                                      const BlockObserver& also) {
  settings.Validate();
  using acquisition::Quantity;
  const auto& info = reader.info();
  if (info.depth_indexed) {
    throw InputError(info.path, "",
                     "expected a time-indexed recording for the 10 Hz series (depth-indexed logs "
                     "are observed by depth)");
  }
  if (!(info.sample_rate_hz >= kLowestRateHz)) {
    throw InputError(info.path, "sample rate",
                     "expected a rate of at least " + Significant(kLowestRateHz) +
                         " Hz for the analysis series, got " + Significant(info.sample_rate_hz) +
                         " Hz");
  }
  // Below the analysis rate the series is at the log's own rate, its filters designed for
  // that rate at the same fractions of it as section 5.1's at 10 Hz.
  const double analysis_rate_hz = std::min(settings.analysis_rate_hz, info.sample_rate_hz);
  const double design_scale = analysis_rate_hz / settings.analysis_rate_hz;
  // Input samples per analysis instant: a whole number for the thesis's 1 kHz (decimated), any
  // other ratio for a logger's own rate (25 Hz: 2.5, resampled by band-limited
  // interpolation).
  const double ratio = filters::IsWholeRatio(info.sample_rate_hz / analysis_rate_hz)
                           ? std::round(info.sample_rate_hz / analysis_rate_hz)
                           : info.sample_rate_hz / analysis_rate_hz;
  const auto require = [&](Quantity q) {
    const auto channel = reader.ChannelOf(q);
    if (!channel) {
      throw InputError(map_path, "channels",
                       "expected a " + std::string(acquisition::QuantityName(q)) +
                           " channel, which the analysis series needs");
    }
    return *channel;
  };
  const std::size_t feed = require(Quantity::kFeedPressure);
  const std::size_t speed = require(Quantity::kRotarySpeed);
  const std::size_t rot = require(Quantity::kRotationPressure);
  if (!reader.has_depth()) {
    throw InputError(map_path, "channels",
                     "expected a head_position, bit_depth, hole_depth or penetration_rate "
                     "channel, from which the analysis series takes the depth");
  }

  const std::size_t channels = reader.channels().size();
  const auto anti_alias = filters::ButterworthLowPass(
      settings.anti_alias_order, settings.anti_alias_hz * design_scale, info.sample_rate_hz);
  SeriesLayout series;
  series.rate_hz = analysis_rate_hz;
  series.depth_source = reader.depth_source();
  series.anti_alias_minus3db_hz = filters::Summarize(anti_alias, info.sample_rate_hz).minus3db_hz;
  const auto taps = filters::FirLowPass(
      settings.depth_fir_order, settings.depth_fir_cutoff_hz * design_scale, analysis_rate_hz);
  series.depth_fir_minus3db_hz = filters::Summarize(taps, analysis_rate_hz).minus3db_hz;
  std::vector<bool> kept(channels, false);  // the channels AnalysisSeries::others holds
  std::vector<std::size_t> kept_channels;
  for (std::size_t c = 0; c < channels; ++c) {
    if (c == feed || c == speed || c == rot) continue;
    const Quantity q = reader.channels()[c].quantity;
    if (settings.others &&
        std::find(settings.others->begin(), settings.others->end(), q) == settings.others->end())
      continue;
    kept[c] = true;
    kept_channels.push_back(c);
    const bool rms = q == Quantity::kVibrationAxial || q == Quantity::kVibrationTransverse ||
                     q == Quantity::kVibrationLongitudinal;
    series.other_names.push_back(reader.channels()[c].name + (rms ? "_rms" : ""));
    series.other_quantities.push_back(q);
  }
  std::vector<std::vector<double>> decimated(channels);
  // The vibration channels carry nothing below 10 Hz (section 4.2): the anti-alias filter
  // would remove them whole, so each analysis instant gets their RMS over its window
  // instead.
  std::vector<bool> vibration(channels, false);
  std::vector<double> squares(channels, 0.0);
  std::vector<std::size_t> filtered;
  std::vector<std::unique_ptr<filters::Resampler>> resamplers;
  for (std::size_t c = 0; c < channels; ++c) {
    const Quantity q = reader.channels()[c].quantity;
    vibration[c] = q == Quantity::kVibrationAxial || q == Quantity::kVibrationTransverse ||
                   q == Quantity::kVibrationLongitudinal;
    if (vibration[c]) continue;
    filtered.push_back(c);
    resamplers.push_back(filters::MakeResampler(ratio, info.sample_rate_hz, anti_alias));
  }
  filters::MultichannelDecimator decimator(filtered, std::move(resamplers));
  std::vector<std::vector<double>> decimated_filtered(filtered.size());
  // A sample that is unknown (a gap in the log, an empty cell) is fed to the filter as the
  // last known value (MultichannelDecimator); every analysis instant whose window holds an
  // unknown sample, or follows one by less than the filter's settling time, is unknown
  // itself.
  const auto settle_samples = static_cast<int>(
      std::ceil(kSettleCycles / (settings.anti_alias_hz * design_scale) * info.sample_rate_hz));
  std::vector<int> settle_left(channels, 0);
  std::vector<bool> window_unknown(channels, false);
  std::vector<std::vector<bool>> unknown(channels);
  // Instant m is at input position t_m = (m + 1) r - 1; it closes its window at the first
  // input k >= t_m, and the hole depth is interpolated there between inputs k - 1 and k (for
  // a whole ratio t_m is an input, and it is that input's).
  std::int64_t input = 0;
  std::int64_t window_samples = 0;
  double previous_hole_ft = kNaN;
  const auto position = [&](std::size_t m) { return static_cast<double>(m + 1) * ratio - 1.0; };
  bool window_on_bottom = true;
  if (info.frames > 0) {
    series.expected_rows = static_cast<std::size_t>(static_cast<double>(info.frames) / ratio) + 1;
  }
  consumer.Begin(series);
  const std::size_t width = series.other_names.size();

  // The rows are made in two steps. First, as their instants' values come out of the
  // filters: feed, speed, rotation and the other channels, held in `pending` (row
  // `next_row` first) and the filters' values dropped. Then, once final, the rest of each
  // row, and the rows given to the consumer and dropped.
  std::vector<SeriesRow> pending;
  std::vector<double> pending_others;
  std::size_t next_row = 0;
  std::size_t consumed = 0;  // rows made: next_row + pending.size()
  // Per analysis instant, from instant `instant_base` on: the hole depth, whether all
  // samples of the decimation window were on bottom, and the depth through the
  // delay-compensated FIR (which lags the hole depths by its delay until the end).
  std::vector<double> hole;
  std::vector<bool> on_bottom;
  std::vector<double> depth;
  std::size_t instant_base = 0;
  std::size_t instants = 0;
  bool any_hole_ft = false;
  filters::DelayCompensatedFir depth_fir(taps);
  // R is unknown where the depth FIR reaches an off-bottom sample.
  const std::size_t reach = depth_fir.delay();
  const double per_hour = analysis_rate_hz * 3600.0;
  // The other channels are unknown inside their invalid spans (a dead bailing-air
  // transducer, say), when the reader watched their health. A span is found at most this
  // long (and two samples) after its start, so a row before the newest index less it is
  // final; each channel's spans from its cursor on can still reach the next row.
  double look_back_s = 0.0;
  for (const std::size_t c : kept_channels)
    look_back_s = std::max(look_back_s, reader.health()[c].look_back());
  look_back_s += 2.0 / info.sample_rate_hz;
  std::vector<std::size_t> span_cursor(width, 0);
  const auto time_of = [&](std::size_t m) { return position(m) / info.sample_rate_hz; };
  // Gives the rows that are final: all of them at the end, else those whose depth FIR
  // look-ahead has come in and that lie before `judged_before_s`.
  const auto finish_rows = [&](bool at_end, double judged_before_s) {
    std::size_t ready = consumed;
    if (!at_end) {
      ready = std::min(ready, instants > reach ? instants - reach : 0);
      while (ready > next_row && time_of(ready - 1) >= judged_before_s) --ready;
    }
    if (ready <= next_row) return;
    const auto off_between = [&](long from, long to) {  // inclusive, clamped
      from = std::max(0L, from);
      to = std::min(static_cast<long>(instants) - 1, to);
      int off = 0;
      for (long j = from; j <= to; ++j)
        off += on_bottom[static_cast<std::size_t>(j) - instant_base] ? 0 : 1;
      return off;
    };
    for (std::size_t m = next_row; m < ready; ++m) {
      SeriesRow& row = pending[m - next_row];
      row.time_s = time_of(m);
      row.depth_ft = depth[m - instant_base];
      row.hole_depth_ft = hole[m - instant_base];
      row.dist_psi = settings.friction ? row.rot_psi - settings.friction->RotPsi(row.rpm)  // eq 5.9
                                       : kNaN;
      row.on_bottom = on_bottom[m - instant_base];
      const long i = static_cast<long>(m);
      const bool known =
          m > 0 && off_between(i - 1 - static_cast<long>(reach), i + static_cast<long>(reach)) == 0;
      row.rate_ft_per_hr = known ? (row.depth_ft - depth[m - 1 - instant_base]) * per_hour : kNaN;
      row.rn_in_per_rev = std::isfinite(row.rate_ft_per_hr) && row.rpm >= settings.min_rpm_for_rn
                              ? row.rate_ft_per_hr / (5.0 * row.rpm)
                              : kNaN;
    }
    const std::size_t count = ready - next_row;
    const double first_s = time_of(next_row);
    for (std::size_t i = 0; i < width; ++i) {
      const std::vector<acquisition::InvalidSpan>& spans =
          reader.health()[kept_channels[i]].spans();
      std::size_t& cursor = span_cursor[i];
      while (cursor < spans.size() && spans[cursor].end_s < first_s) ++cursor;
      for (std::size_t k = cursor; k < spans.size(); ++k) {
        for (std::size_t at = 0; at < count; ++at) {
          const double t = pending[at].time_s;
          if (t >= spans[k].start_s && t <= spans[k].end_s) pending_others[at * width + i] = kNaN;
        }
      }
    }
    consumer.Take(std::span<const SeriesRow>(pending).first(count),
                  std::span<const double>(pending_others).first(count * width));
    pending.erase(pending.begin(), pending.begin() + static_cast<long>(count));
    pending_others.erase(pending_others.begin(),
                         pending_others.begin() + static_cast<long>(count * width));
    next_row = ready;
    // The next row looks back to instant next_row - 1 - reach.
    const std::size_t keep_from = next_row > reach + 1 ? next_row - 1 - reach : 0;
    if (keep_from > instant_base) {
      const auto drop = static_cast<long>(keep_from - instant_base);
      hole.erase(hole.begin(), hole.begin() + drop);
      on_bottom.erase(on_bottom.begin(), on_bottom.begin() + drop);
      depth.erase(depth.begin(), depth.begin() + drop);
      instant_base = keep_from;
    }
  };
  std::vector<std::size_t> filtered_slot(channels, 0);
  for (std::size_t i = 0; i < filtered.size(); ++i) filtered_slot[filtered[i]] = i;
  const auto column = [&](std::size_t c) -> std::vector<double>& {
    return vibration[c] ? decimated[c] : decimated_filtered[filtered_slot[c]];
  };
  const auto emit_rows = [&](std::size_t made) {
    std::size_t ready = made;
    for (std::size_t c = 0; c < channels; ++c) {
      ready = std::min(ready, consumed + std::min(column(c).size(), unknown[c].size()));
    }
    for (std::size_t m = consumed; m < ready; ++m) {
      const std::size_t at = m - consumed;
      const auto value = [&](std::size_t c) { return unknown[c][at] ? kNaN : column(c)[at]; };
      SeriesRow row;
      row.feed_psi = value(feed);
      row.rpm = value(speed);
      row.rot_psi = value(rot);
      pending.push_back(row);
      for (std::size_t c = 0; c < channels; ++c) {
        if (kept[c]) pending_others.push_back(value(c));
      }
    }
    const auto taken = static_cast<long>(ready - consumed);
    for (std::size_t c = 0; c < channels; ++c) {
      column(c).erase(column(c).begin(), column(c).begin() + taken);
      unknown[c].erase(unknown[c].begin(), unknown[c].begin() + taken);
    }
    consumed = ready;
  };
  // The block's samples that close an instant's window, and each window's length.
  std::vector<std::size_t> closes;
  std::vector<std::int64_t> close_samples;
  acquisition::Block block;
  while (reader.Next(block)) {
    if (also) also(block);
    decimator.ProcessBlock(block.channels, decimated_filtered);
    closes.clear();
    close_samples.clear();
    for (std::size_t k = 0; k < block.index.size(); ++k, ++input) {
      window_on_bottom = window_on_bottom && block.on_bottom[k];
      ++window_samples;
      const double hole_ft = block.hole_depth_ft[k];
      const double t = position(instants);
      if (static_cast<double>(input) >= t - 1e-9) {
        const double after = t - static_cast<double>(input - 1);  // (0, 1]
        const double at_ft = after >= 1.0 - 1e-9 || !std::isfinite(previous_hole_ft)
                                 ? hole_ft
                                 : previous_hole_ft + after * (hole_ft - previous_hole_ft);
        hole.push_back(at_ft);
        any_hole_ft = any_hole_ft || std::isfinite(at_ft);
        depth_fir.Push(at_ft, depth);
        ++instants;
        on_bottom.push_back(window_on_bottom);
        closes.push_back(k);
        close_samples.push_back(window_samples);
        window_samples = 0;
        window_on_bottom = true;
      }
      previous_hole_ft = hole_ft;
    }
    // Each channel over the block, window by window; a channel with every sample known and
    // no gap still settling (nearly always) only closes its windows.
    for (std::size_t c = 0; c < channels; ++c) {
      const std::vector<double>& v = block.channels[c];
      const bool rms = vibration[c];
      const auto square = [](double x) { return x * x; };
      int settle = settle_left[c];
      bool window = window_unknown[c];
      const bool all_known = settle == 0 && AllFinite(v);
      const auto judge = [&](std::size_t from, std::size_t to) {  // [from, to)
        if (all_known) return;
        for (std::size_t k = from; k < to; ++k) {
          if (!std::isfinite(v[k])) settle = settle_samples + 1;
          window = window || settle > 0;
          if (settle > 0) --settle;
        }
      };
      double sum = squares[c];
      std::size_t from = 0;
      for (std::size_t i = 0; i < closes.size(); ++i) {
        judge(from, closes[i] + 1);
        unknown[c].push_back(window);
        window = false;
        if (rms) {
          sum += SumOf(std::span(v).subspan(from, closes[i] + 1 - from), square);
          decimated[c].push_back(std::sqrt(sum / static_cast<double>(close_samples[i])));
          sum = 0.0;
        }
        from = closes[i] + 1;
      }
      // The samples after the block's last close open the next window.
      judge(from, v.size());
      if (rms) {
        sum += SumOf(std::span(v).subspan(from), square);
      }
      settle_left[c] = settle;
      window_unknown[c] = window;
      squares[c] = sum;
    }
    emit_rows(instants);
    if (!block.index.empty()) finish_rows(false, block.index.back() - look_back_s);
  }
  decimator.Flush(decimated_filtered);
  emit_rows(instants);
  depth_fir.Finish(depth);
  if (instants == 0) return reader.warnings();
  // R needs a depth: a depth channel that is unknown, or invalid, from end to end gives none.
  const std::size_t depth_channel = *reader.depth_channel();
  std::int64_t invalid = 0;
  for (const acquisition::InvalidSpan& span : reader.health()[depth_channel].spans())
    invalid += span.last_sample - span.first_sample + 1;
  const bool dead = invalid >= reader.samples_read();
  if (dead || !any_hole_ft) {
    const std::string name(acquisition::QuantityName(reader.channels()[depth_channel].quantity));
    throw InputError(info.path, name,
                     "expected a " + name +
                         " that gives a hole depth; it is invalid over the whole log (a dead "
                         "transducer, or a hole not drilled)");
  }
  finish_rows(true, 0.0);
  return reader.warnings();
}

namespace {

// Keeps every row: the series whole.
class SeriesCollector final : public SeriesConsumer {
 public:
  explicit SeriesCollector(AnalysisSeries& series) : series_(series) {}
  void Begin(const SeriesLayout& layout) override {
    static_cast<SeriesLayout&>(series_) = layout;
    series_.rows.reserve(layout.expected_rows);
    series_.others.reserve(layout.expected_rows * layout.other_names.size());
  }
  void Take(std::span<const SeriesRow> rows, std::span<const double> others) override {
    series_.rows.insert(series_.rows.end(), rows.begin(), rows.end());
    series_.others.insert(series_.others.end(), others.begin(), others.end());
  }

 private:
  AnalysisSeries& series_;
};

}  // namespace

AnalysisSeries DeriveSeries(acquisition::RecordingReader& reader,
                            const std::string& map_path,
                            const SeriesSettings& settings,
                            const BlockObserver& also) {
  AnalysisSeries series;
  SeriesCollector collector(series);
  series.warnings = StreamSeries(reader, map_path, settings, collector, also);
  return series;
}

int SeriesLayout::OtherColumn(acquisition::Quantity quantity) const {
  for (std::size_t i = 0; i < other_quantities.size(); ++i) {
    if (other_quantities[i] == quantity) return static_cast<int>(i);
  }
  return -1;
}

std::span<const double> AnalysisSeries::OthersOf(std::size_t m) const {
  const std::size_t width = other_names.size();
  return std::span<const double>(others).subspan(m * width, width);
}

std::size_t AnalysisSeries::FirstRowFrom(double time_s) const {
  const auto first =
      std::lower_bound(rows.begin(), rows.end(), time_s,
                       [](const SeriesRow& row, double t) { return row.time_s < t; });
  return static_cast<std::size_t>(first - rows.begin());
}

double AnalysisSeries::Other(std::size_t m, int column) const {
  return column >= 0 ? others[m * other_names.size() + static_cast<std::size_t>(column)] : kNaN;
}

SeriesSampler::SeriesSampler(const SeriesLayout& layout)
    : axes_{layout.OtherColumn(acquisition::Quantity::kVibrationAxial),
            layout.OtherColumn(acquisition::Quantity::kVibrationTransverse),
            layout.OtherColumn(acquisition::Quantity::kVibrationLongitudinal)},
      bailing_(layout.OtherColumn(acquisition::Quantity::kBailingAirPressure)),
      speed_setpoint_(layout.OtherColumn(acquisition::Quantity::kRotarySpeedSetpoint)) {}

ObservationSample SeriesSampler::Sample(const SeriesRow& r, std::span<const double> others) const {
  const auto other = [&](int c) { return c >= 0 ? others[static_cast<std::size_t>(c)] : kNaN; };
  return {r.depth_ft,      r.feed_psi,
          r.rpm,           other(speed_setpoint_),
          r.rot_psi,       r.rate_ft_per_hr,
          r.rn_in_per_rev, {other(axes_[0]), other(axes_[1]), other(axes_[2])},
          other(bailing_)};
}

std::unique_ptr<acquisition::RecordingReader> OpenSeriesReader(const std::string& recording_path,
                                                               const acquisition::ChannelMap& map,
                                                               const std::string& map_file) {
  using acquisition::Quantity;
  return std::make_unique<acquisition::RecordingReader>(
      recording_path, map, map_file,
      std::vector<Quantity>{Quantity::kFeedPressure, Quantity::kRotarySpeed,
                            Quantity::kRotationPressure},
      "the analysis series");
}

AnalysisSeries DeriveSeriesOfFile(const std::string& recording_path,
                                  const std::string& map_path,
                                  const SeriesSettings& settings) {
  const std::string map_file = acquisition::ResolveChannelMap(recording_path, map_path);
  const auto reader =
      OpenSeriesReader(recording_path, acquisition::ReadChannelMap(map_file), map_file);
  return DeriveSeries(*reader, map_file, settings);
}

void SeriesSettings::Validate() const {
  SettingsCheck("series")
      .Positive(analysis_rate_hz, "analysis_rate_hz")
      .That(anti_alias_order >= 1 && anti_alias_order <= 20, "anti_alias_order", "1 to 20")
      .Positive(anti_alias_hz, "anti_alias_hz")
      .That(anti_alias_hz < analysis_rate_hz / 2.0, "anti_alias_hz",
            "a cut-off below the analysis rate's Nyquist frequency")
      .That(depth_fir_order >= 2 && depth_fir_order % 2 == 0, "depth_fir_order",
            "an even order of 2 or more (its delay a whole number of samples)")
      .Positive(depth_fir_cutoff_hz, "depth_fir_cutoff_hz")
      .That(depth_fir_cutoff_hz < analysis_rate_hz / 2.0, "depth_fir_cutoff_hz",
            "a cut-off below the analysis rate's Nyquist frequency")
      .NonNegative(min_rpm_for_rn, "min_rpm_for_rn");
}

}  // namespace drillkit::regression

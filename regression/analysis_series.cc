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

AnalysisSeries DeriveSeries(acquisition::RecordingReader& reader,
                            const std::string& map_path,
                            const SeriesSettings& settings,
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
  AnalysisSeries series;
  series.rate_hz = analysis_rate_hz;
  series.depth_source = reader.depth_source();
  series.anti_alias_minus3db_hz = filters::Summarize(anti_alias, info.sample_rate_hz).minus3db_hz;
  std::vector<bool> kept(channels, false);  // the channels AnalysisSeries::others holds
  for (std::size_t c = 0; c < channels; ++c) {
    if (c == feed || c == speed || c == rot) continue;
    const Quantity q = reader.channels()[c].quantity;
    if (settings.others &&
        std::find(settings.others->begin(), settings.others->end(), q) == settings.others->end())
      continue;
    kept[c] = true;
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
  std::vector<double> hole;     // hole depth at each analysis instant
  std::vector<bool> on_bottom;  // all samples of the decimation window on bottom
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
  // The rows are made as their instants' values come out of the filters, and those values
  // dropped, so that the series is not held twice. Column c's values (and unknown flags)
  // from instant `consumed` on.
  if (info.frames > 0) {
    const auto rows = static_cast<std::size_t>(static_cast<double>(info.frames) / ratio) + 1;
    series.rows.reserve(rows);
    series.others.reserve(rows * series.other_names.size());
  }
  std::size_t consumed = 0;
  std::vector<std::size_t> filtered_slot(channels, 0);
  for (std::size_t i = 0; i < filtered.size(); ++i) filtered_slot[filtered[i]] = i;
  const auto column = [&](std::size_t c) -> std::vector<double>& {
    return vibration[c] ? decimated[c] : decimated_filtered[filtered_slot[c]];
  };
  const auto emit_rows = [&](std::size_t instants) {
    std::size_t ready = instants;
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
      series.rows.push_back(row);
      for (std::size_t c = 0; c < channels; ++c) {
        if (kept[c]) series.others.push_back(value(c));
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
      const double t = position(hole.size());
      if (static_cast<double>(input) >= t - 1e-9) {
        const double after = t - static_cast<double>(input - 1);  // (0, 1]
        hole.push_back(after >= 1.0 - 1e-9 || !std::isfinite(previous_hole_ft)
                           ? hole_ft
                           : previous_hole_ft + after * (hole_ft - previous_hole_ft));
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
    emit_rows(hole.size());
  }
  decimator.Flush(decimated_filtered);
  emit_rows(hole.size());
  series.warnings = reader.warnings();
  const std::size_t n = hole.size();
  if (n == 0) return series;
  // R needs a depth: a depth channel that is unknown, or invalid, from end to end gives none.
  const std::size_t depth_channel = *reader.depth_channel();
  std::int64_t invalid = 0;
  for (const acquisition::InvalidSpan& span : reader.health()[depth_channel].spans())
    invalid += span.last_sample - span.first_sample + 1;
  const bool dead = invalid >= reader.samples_read();
  if (dead || std::none_of(hole.begin(), hole.end(), [](double d) { return std::isfinite(d); })) {
    const std::string name(acquisition::QuantityName(reader.channels()[depth_channel].quantity));
    throw InputError(info.path, name,
                     "expected a " + name +
                         " that gives a hole depth; it is invalid over the whole log (a dead "
                         "transducer, or a hole not drilled)");
  }
  const auto taps = filters::FirLowPass(
      settings.depth_fir_order, settings.depth_fir_cutoff_hz * design_scale, analysis_rate_hz);
  series.depth_fir_minus3db_hz = filters::Summarize(taps, analysis_rate_hz).minus3db_hz;
  const std::vector<double> depth = filters::FilterDelayCompensated(taps, hole);
  // R is unknown where the depth FIR reaches an off-bottom sample.
  const long reach = static_cast<long>(taps.size() / 2);
  std::vector<int> off_prefix(n + 1, 0);
  for (std::size_t m = 0; m < n; ++m) off_prefix[m + 1] = off_prefix[m] + (on_bottom[m] ? 0 : 1);
  const auto off_between = [&](long from, long to) {  // inclusive, clamped
    from = std::max(0L, from);
    to = std::min(static_cast<long>(n) - 1, to);
    return from > to ? 0
                     : off_prefix[static_cast<std::size_t>(to) + 1] -
                           off_prefix[static_cast<std::size_t>(from)];
  };
  const double per_hour = analysis_rate_hz * 3600.0;
  for (std::size_t m = 0; m < series.rows.size(); ++m) {
    SeriesRow& row = series.rows[m];
    row.time_s = position(m) / info.sample_rate_hz;
    row.depth_ft = depth[m];
    row.hole_depth_ft = hole[m];
    row.dist_psi = kNaN;
    row.on_bottom = on_bottom[m];
    const long i = static_cast<long>(m);
    const bool known = m > 0 && off_between(i - 1 - reach, i + reach) == 0;
    row.rate_ft_per_hr = known ? (depth[m] - depth[m - 1]) * per_hour : kNaN;
    row.rn_in_per_rev = std::isfinite(row.rate_ft_per_hr) && row.rpm >= settings.min_rpm_for_rn
                            ? row.rate_ft_per_hr / (5.0 * row.rpm)
                            : kNaN;
  }
  // The other channels are unknown inside their invalid spans (a dead bailing-air
  // transducer, say), when the reader watched their health.
  std::size_t other = 0;
  const std::size_t width = series.other_names.size();
  for (std::size_t c = 0; c < channels; ++c) {
    if (!kept[c]) continue;
    for (const acquisition::InvalidSpan& span : reader.health()[c].spans()) {
      for (std::size_t m = series.FirstRowFrom(span.start_s);
           m < series.rows.size() && series.rows[m].time_s <= span.end_s; ++m) {
        series.others[m * width + other] = kNaN;
      }
    }
    ++other;
  }
  if (settings.friction) ApplyFriction(series, *settings.friction);
  return series;
}

int AnalysisSeries::OtherColumn(acquisition::Quantity quantity) const {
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

SeriesSampler::SeriesSampler(const AnalysisSeries& series)
    : series_(series),
      axes_{series.OtherColumn(acquisition::Quantity::kVibrationAxial),
            series.OtherColumn(acquisition::Quantity::kVibrationTransverse),
            series.OtherColumn(acquisition::Quantity::kVibrationLongitudinal)},
      bailing_(series.OtherColumn(acquisition::Quantity::kBailingAirPressure)),
      speed_setpoint_(series.OtherColumn(acquisition::Quantity::kRotarySpeedSetpoint)) {}

ObservationSample SeriesSampler::Sample(std::size_t m) const {
  const SeriesRow& r = series_.rows[m];
  const auto other = [&](int c) { return series_.Other(m, c); };
  return {r.depth_ft,
          r.feed_psi,
          r.rpm,
          other(speed_setpoint_),
          r.rot_psi,
          r.dist_psi,
          r.rate_ft_per_hr,
          r.rn_in_per_rev,
          {other(axes_[0]), other(axes_[1]), other(axes_[2])},
          other(bailing_)};
}

void ApplyFriction(AnalysisSeries& series, const model::RotationFriction& friction) {
  for (SeriesRow& row : series.rows)
    row.dist_psi = row.rot_psi - friction.RotPsi(row.rpm);  // eq 5.9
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

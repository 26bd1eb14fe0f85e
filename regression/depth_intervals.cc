#include "regression/depth_intervals.h"

#include <cmath>
#include <limits>
#include <map>

#include "acquisition/recording.h"
#include "core/error.h"
#include "core/settings_check.h"

namespace drillkit::regression {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

DepthIntervals::DepthIntervals(const DepthIntervalSettings& settings) : settings_(settings) {
  settings_.Validate();
}

DepthIntervals::Interval& DepthIntervals::At(double depth_ft) {
  const auto k = static_cast<long>(std::floor(depth_ft / settings_.interval_ft));
  return intervals_.try_emplace(k, Interval{{}, kNaN, kNaN}).first->second;
}

void DepthIntervals::AddRow(const SeriesRow& row, ObservationSample sample) {
  if (!row.on_bottom || !(row.hole_depth_ft >= 0.0) || !(row.rpm >= settings_.min_rpm)) return;
  Interval& interval = At(row.hole_depth_ft);
  if (std::isnan(interval.first_s)) interval.first_s = row.time_s;
  interval.last_s = row.time_s;
  sample.depth_ft = row.hole_depth_ft;
  interval.accumulator.Add(sample);
}

void DepthIntervals::AddAtDepth(double depth_ft, const ObservationSample& sample) {
  At(depth_ft).accumulator.Add(sample);
}

std::vector<Observation> DepthIntervals::Finish(
    const model::Strata& strata, const std::optional<model::RotationFriction>& friction) const {
  std::vector<Observation> out;
  for (const auto& [k, interval] : intervals_) {
    if (interval.accumulator.samples() < settings_.min_samples) continue;
    const State state{
        0, "depth", interval.first_s, interval.last_s, interval.first_s, interval.last_s};
    const double from_ft = static_cast<double>(k) * settings_.interval_ft;
    out.push_back(interval.accumulator.Finish(state, strata, from_ft,
                                              from_ft + settings_.interval_ft, friction));
  }
  return out;
}

std::vector<Observation> ObserveByDepth(const AnalysisSeries& series,
                                        const model::Strata& strata,
                                        const DepthIntervalSettings& settings,
                                        const std::optional<model::RotationFriction>& friction) {
  DepthIntervals intervals(settings);
  const SeriesSampler sampler(series);
  for (std::size_t m = 0; m < series.rows.size(); ++m) {
    intervals.AddRow(series.rows[m], sampler.Sample(series.rows[m], series.OthersOf(m)));
  }
  return intervals.Finish(strata, friction);
}

DepthLogObservations ObserveDepthIndexedLog(
    const std::string& log_path,
    const std::string& map_path,
    const model::Strata& strata,
    const DepthIntervalSettings& settings,
    const std::optional<model::RotationFriction>& friction) {
  using acquisition::Quantity;
  acquisition::RecordingReader reader(log_path, acquisition::ReadChannelMap(map_path), map_path,
                                      {Quantity::kRotarySpeed, Quantity::kPenetrationRate},
                                      "observations by depth");
  return ObserveDepthIndexedLog(reader, map_path, strata, settings, friction);
}

DepthLogObservations ObserveDepthIndexedLog(
    acquisition::RecordingReader& reader,
    const std::string& map_path,
    const model::Strata& strata,
    const DepthIntervalSettings& settings,
    const std::optional<model::RotationFriction>& friction) {
  using acquisition::Quantity;
  settings.Validate();
  const acquisition::ChannelMap& map = reader.map();
  for (const Quantity q : {Quantity::kRotarySpeed, Quantity::kPenetrationRate}) {
    map.Require(q, "observations by depth", map_path);
  }
  if (!reader.info().depth_indexed) {
    throw InputError(map_path, "csv.index",
                     "expected a depth index (\"index\": \"depth\") for a depth-indexed log");
  }
  DepthLogObservations result;
  const auto feed = reader.ChannelOf(Quantity::kFeedPressure);
  const auto wob = reader.ChannelOf(Quantity::kWeightOnBit);
  if (!feed && !wob) {
    throw InputError(map_path, "channels",
                     "expected a feed_pressure or weight_on_bit channel for W");
  }
  const std::size_t w = feed ? *feed : *wob;
  result.quantities.w = feed ? Quantity::kFeedPressure : Quantity::kWeightOnBit;
  const auto pressure = reader.ChannelOf(Quantity::kRotationPressure);
  const auto torque = reader.ChannelOf(Quantity::kTorque);
  const std::optional<std::size_t> rotation = pressure ? pressure : torque;
  // A torque is the rotation pressure the rig's K_p makes of it (eq 4.12), where the map
  // gives K_p; otherwise it stays torque, and has no P_dist.
  const double psi_per_load = pressure || !torque  ? 1.0
                              : map.rig.hydraulics ? 1.0 / map.rig.hydraulics->torque_ft_lbf_per_psi
                                                   : kNaN;
  result.quantities.rotation =
      std::isfinite(psi_per_load) ? Quantity::kRotationPressure : Quantity::kTorque;
  result.hydraulics = map.rig.hydraulics;
  const std::size_t speed = *reader.ChannelOf(Quantity::kRotarySpeed);
  const std::size_t rate = *reader.ChannelOf(Quantity::kPenetrationRate);
  const auto optional_channel = [&](Quantity q) { return reader.ChannelOf(q); };
  const std::optional<std::size_t> axes[3] = {optional_channel(Quantity::kVibrationAxial),
                                              optional_channel(Quantity::kVibrationTransverse),
                                              optional_channel(Quantity::kVibrationLongitudinal)};
  const auto bailing = optional_channel(Quantity::kBailingAirPressure);
  const auto speed_setpoint = optional_channel(Quantity::kRotarySpeedSetpoint);

  DepthIntervals intervals(settings);
  const bool in_psi = std::isfinite(psi_per_load);
  acquisition::Block block;
  while (reader.Next(block)) {
    for (std::size_t k = 0; k < block.index.size(); ++k) {
      const double depth_ft = block.index[k];
      if (!std::isfinite(depth_ft)) continue;
      const auto value = [&](std::optional<std::size_t> c) {
        return c ? block.channels[*c][k] : kNaN;
      };
      const double rpm = block.channels[speed][k];
      const double r = block.channels[rate][k];
      const double load = value(rotation) * (in_psi ? psi_per_load : 1.0);
      const double rn = rpm >= 1.0 ? r / (5.0 * rpm) : kNaN;  // as SeriesSettings::min_rpm_for_rn
      intervals.AddAtDepth(depth_ft, {depth_ft,
                                      block.channels[w][k],
                                      rpm,
                                      value(speed_setpoint),
                                      load,
                                      r,
                                      rn,
                                      {value(axes[0]), value(axes[1]), value(axes[2])},
                                      value(bailing)});
    }
  }
  // dist (eq 5.9) only where the load is in psi, as the friction line is.
  result.observations = intervals.Finish(strata, in_psi ? friction : std::nullopt);
  result.warnings = reader.warnings();
  return result;
}

void DepthIntervalSettings::Validate() const {
  SettingsCheck("depth interval")
      .Positive(interval_ft, "interval_ft")
      .That(min_samples >= 1, "min_samples", "at least 1 sample")
      .NonNegative(min_rpm, "min_rpm");
}

}  // namespace drillkit::regression

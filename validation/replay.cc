#include "validation/replay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "filters/fir.h"
#include "filters/zero_phase.h"
#include "sim/plant.h"

namespace drillkit::validation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr int kEveryRock = -2;

// The fit over the samples of rock `rock` (an index into Replay::rock_ids, or kEveryRock)
// where both are known.
ChannelFit Fit(const std::vector<double>& y,
               const std::vector<double>& y_hat,
               const std::vector<int>& rocks,
               int rock) {
  ChannelFit f;
  const auto counted = [&](std::size_t k) {
    return (rock == kEveryRock || rocks[k] == rock) && std::isfinite(y[k]) &&
           std::isfinite(y_hat[k]);
  };
  double mean = 0.0;
  std::size_t both = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (counted(k)) ++both, mean += y[k];
  }
  if (both == 0) return {kNaN, kNaN, 0};
  mean /= static_cast<double>(both);
  double error = 0.0, spread = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (!counted(k)) continue;
    error += (y[k] - y_hat[k]) * (y[k] - y_hat[k]);
    spread += (y[k] - mean) * (y[k] - mean);
  }
  f.samples = static_cast<int>(both);
  f.rms_error = std::sqrt(error / static_cast<double>(both));
  f.fit_percent = spread > 0.0 ? 100.0 * (1.0 - std::sqrt(error / spread)) : kNaN;
  return f;
}

std::vector<Parting> Partings(Channel c, const Replay& r, double rate_hz) {
  const auto& y = r.recorded[c];
  const auto& y_hat = r.simulated[c];
  double mean = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (std::isfinite(y[k]) && std::isfinite(y_hat[k])) mean += std::abs(y[k]), ++n;
  }
  if (n == 0) return {};
  mean /= n;
  const double threshold = std::max(3.0 * r.overall[c].rms_error, 0.05 * mean);
  const std::size_t min_run = static_cast<std::size_t>(std::lround(0.5 * rate_hz));
  std::vector<Parting> out;
  std::size_t start = 0;
  bool open = false;
  Parting current;
  for (std::size_t k = 0; k <= y.size(); ++k) {
    const double e = k < y.size() ? y_hat[k] - y[k] : kNaN;
    const bool beyond = std::isfinite(e) && std::abs(e) > threshold;
    if (beyond && !open) {
      open = true, start = k;
      current = {c, r.time_s[k], r.time_s[k], e};
    }
    if (beyond && std::abs(e) > std::abs(current.peak_error)) current.peak_error = e;
    if (!beyond && open) {
      open = false;
      current.end_s = r.time_s[k - 1];
      if (k - start >= min_run) out.push_back(current);
    }
  }
  std::sort(out.begin(), out.end(), [](const Parting& a, const Parting& b) {
    return std::abs(a.peak_error) > std::abs(b.peak_error);
  });
  if (out.size() > 3) out.resize(3);
  return out;
}

}  // namespace

const std::string& Replay::RockAt(std::size_t k) const {
  static const std::string kNone;
  return rock[k] < 0 ? kNone : rock_ids[static_cast<std::size_t>(rock[k])];
}

Replay ReplayLog(const regression::AnalysisSeries& series,
                 const model::DrillModel& model,
                 const model::Strata& strata) {
  Replay r;
  const auto& rows = series.rows;
  if (rows.empty()) return r;
  const int feed_sp = series.OtherColumn(acquisition::Quantity::kFeedSetpoint);
  const int speed_sp = series.OtherColumn(acquisition::Quantity::kRotarySpeedSetpoint);
  r.used_feed_setpoint = feed_sp >= 0;
  r.used_speed_setpoint = speed_sp >= 0;
  const auto input = [&](std::size_t m, int column, double measured) {
    const double v = column >= 0 ? series.Other(m, column) : measured;
    return std::isfinite(v) ? v : 0.0;
  };
  sim::PlantSettings settings;
  const sim::Plant plant(model, strata, settings);
  const double first_depth = std::isfinite(rows.front().depth_ft) ? rows.front().depth_ft : 0.0;
  sim::PlantState state = plant.Initial(first_depth, input(0, speed_sp, rows.front().rpm),
                                        input(0, feed_sp, rows.front().feed_psi));
  const int steps = static_cast<int>(std::lround(1.0 / (series.rate_hz * settings.step_s)));
  // Every series is as long as the log's: reserved, so that none grows past it.
  for (std::vector<double>* v : {&r.time_s, &r.depth_ft}) v->reserve(rows.size());
  for (std::size_t c = 0; c < 4; ++c) {
    r.recorded[c].reserve(rows.size());
    if (c != kRate) r.simulated[c].reserve(rows.size());
  }
  r.rock.reserve(rows.size());
  std::vector<double> simulated_depth;
  simulated_depth.reserve(rows.size());
  for (std::size_t m = 0; m < rows.size(); ++m) {
    const regression::SeriesRow& row = rows[m];
    r.time_s.push_back(row.time_s);
    r.depth_ft.push_back(row.depth_ft);
    const bool inside = row.depth_ft >= strata.top_ft() && row.depth_ft <= strata.bottom_ft();
    int rock = -1;
    if (inside) {
      const std::string& id = strata.LayerAt(row.depth_ft).rock_id;
      const auto known = std::find(r.rock_ids.begin(), r.rock_ids.end(), id);
      rock = static_cast<int>(known - r.rock_ids.begin());
      if (known == r.rock_ids.end()) r.rock_ids.push_back(id);
    }
    r.rock.push_back(rock);
    r.recorded[kFeed].push_back(row.feed_psi);
    r.recorded[kRot].push_back(row.rot_psi);
    r.recorded[kRpm].push_back(row.rpm);
    r.recorded[kRate].push_back(row.on_bottom ? row.rate_ft_per_hr : kNaN);
    r.simulated[kFeed].push_back(state.feed_psi);
    r.simulated[kRot].push_back(state.rot_psi);
    r.simulated[kRpm].push_back(state.speed_rpm);
    simulated_depth.push_back(state.depth_ft);
    const sim::PlantInputs inputs{input(m, speed_sp, row.rpm), input(m, feed_sp, row.feed_psi),
                                  row.on_bottom};
    for (int k = 0; k < steps; ++k) plant.Advance(state, inputs);
  }
  // The simulated R as the log's was made: the depth FIR with its delay removed, then the
  // first difference (section 5.1).
  const std::vector<double> smooth = filters::FilterDelayCompensated(
      filters::FirLowPass(filters::kDepthFilterOrder, filters::kDepthFilterCutoffHz,
                          series.rate_hz),
      simulated_depth);
  std::vector<double>().swap(simulated_depth);
  r.simulated[kRate].assign(rows.size(), kNaN);
  for (std::size_t k = 1; k < rows.size(); ++k)
    r.simulated[kRate][k] = (smooth[k] - smooth[k - 1]) * series.rate_hz * 3600.0;

  for (std::size_t c = 0; c < 4; ++c)
    r.overall[c] = Fit(r.recorded[c], r.simulated[c], r.rock, kEveryRock);
  // Each rock met, by name.
  std::map<std::string, int> by_name;
  for (std::size_t i = 0; i < r.rock_ids.size(); ++i) by_name[r.rock_ids[i]] = static_cast<int>(i);
  for (const auto& [name, rock] : by_name) {
    RockFit f;
    f.rock = name;
    for (std::size_t c = 0; c < 4; ++c)
      f.channels[c] = Fit(r.recorded[c], r.simulated[c], r.rock, rock);
    r.per_rock.push_back(f);
  }
  for (const Channel c : {kFeed, kRot, kRpm, kRate}) {
    for (const Parting& p : Partings(c, r, series.rate_hz)) r.partings.push_back(p);
  }
  return r;
}

}  // namespace drillkit::validation

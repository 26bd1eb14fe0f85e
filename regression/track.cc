#include "regression/track.h"

#include <algorithm>
#include <cmath>

#include "core/settings_check.h"

namespace drillkit::regression {

void TrackSettings::Validate() const {
  SettingsCheck("track")
      .Positive(process_sd_ln, "process_sd_ln")
      .NonNegative(hole_sd_ln, "hole_sd_ln")
      .NonNegative(cusum_k, "cusum_k")
      .Positive(cusum_h, "cusum_h")
      .That(min_observations >= 2, "min_observations", "at least 2");
}

std::optional<HoleLnK> EstimateHoleLnK(const std::string& hole,
                                       const std::vector<Observation>& rows,
                                       const std::string& rock,
                                       const model::PenetrationRateLaw& law,
                                       int min_observations) {
  std::vector<double> values;
  for (const Observation& o : rows) {
    if (o.rock != rock || !(o.w > 0.0) || !(o.rpm > 0.0) || !(o.rate_ft_per_hr > 0.0)) continue;
    values.push_back(std::log(o.rate_ft_per_hr) - law.x * std::log(o.w) -
                     law.y * std::log(o.rpm));  // eq 5.2 with x and y held
  }
  const auto n = static_cast<int>(values.size());
  if (n < min_observations) return std::nullopt;
  double mean = 0.0;
  for (const double v : values) mean += v / n;
  double squares = 0.0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  return HoleLnK{hole, mean, std::sqrt(squares / (n - 1) / n), n};
}

std::vector<TrackPoint> TrackLnK(const std::vector<HoleLnK>& holes, const TrackSettings& s) {
  s.Validate();
  std::vector<TrackPoint> out;
  double level = 0.0, variance = 0.0, cusum = 0.0;
  const double q = s.process_sd_ln * s.process_sd_ln;
  for (const HoleLnK& h : holes) {
    const double r = h.se * h.se + s.hole_sd_ln * s.hole_sd_ln;
    TrackPoint p;
    p.hole = h;
    if (out.empty()) {
      level = h.ln_k;
      variance = r;
    } else {
      const double predicted = variance + q;
      const double innovation_variance = predicted + r;
      const double innovation = h.ln_k - level;
      p.z = innovation / std::sqrt(innovation_variance);
      const double gain = predicted / innovation_variance;
      level += gain * innovation;
      variance = (1.0 - gain) * predicted;
      cusum = std::max(0.0, cusum - p.z - s.cusum_k);
      if (cusum > s.cusum_h) {
        p.alarm = true;
        p.cusum = cusum;
        cusum = 0.0;
      }
    }
    if (!p.alarm) p.cusum = cusum;
    p.level = level;
    p.level_sd = std::sqrt(variance);
    out.push_back(p);
  }
  return out;
}

}  // namespace drillkit::regression

#include "sim/feed_forward.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace drillkit::sim {

double FeedForPresetPsi(const model::PenetrationRateLaw& law,
                        double rn_in_per_rev,
                        double speed_rpm) {
  return std::pow(5.0 * rn_in_per_rev * std::pow(speed_rpm, 1.0 - law.y) / law.K, 1.0 / law.x);
}

FeedForward::FeedForward(const model::DrillModel& model,
                         const model::Strata& strata,
                         const ControllerSettings& settings)
    : strata_(strata),
      rn_preset_in_per_rev_(settings.rn_preset_in_per_rev),
      feed_max_psi_(settings.feed_max_psi),
      lead_s_(settings.feed_forward.lead_s),
      depth_margin_ft_(settings.feed_forward.depth_margin_ft),
      interface_sd_margin_(settings.feed_forward.interface_sd_margin) {
  for (const model::Layer& layer : strata.layers()) {
    laws_.push_back(layer.rock_id == model::kUnknownRockId
                        ? std::nullopt
                        : std::optional(model.RockById(layer.rock_id).penetration_rate));
  }
}

double FeedForward::Needed(std::size_t layer, double speed_rpm) const {
  if (!laws_[layer]) return std::numeric_limits<double>::quiet_NaN();
  return std::min(FeedForPresetPsi(*laws_[layer], rn_preset_in_per_rev_, speed_rpm), feed_max_psi_);
}

double FeedForward::CapPsi(double depth_ft, double rate_ft_per_hr, double speed_rpm) const {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  if (!(rate_ft_per_hr > 0.0) || !(speed_rpm > 0.0)) return kNone;
  const double lead_ft = lead_s_ * rate_ft_per_hr / 3600.0 + depth_margin_ft_;
  const std::size_t here = strata_.LayerIndexAt(depth_ft);
  const auto& layers = strata_.layers();
  // Approaching the interface below: cap at the next rock's feed if it needs less (a rock the
  // model lacks needs an unknown feed, NaN: no cap).
  if (here + 1 < layers.size() && layers[here].bottom_ft - depth_ft <=
                                      lead_ft + interface_sd_margin_ * layers[here + 1].top_sd_ft) {
    const double next = Needed(here + 1, speed_rpm);
    if (next < Needed(here, speed_rpm)) return next;
  }
  // Just through the interface above: hold the cap for the same lead.
  if (here > 0 &&
      depth_ft - layers[here].top_ft <= lead_ft + interface_sd_margin_ * layers[here].top_sd_ft) {
    const double needed = Needed(here, speed_rpm);
    if (needed < Needed(here - 1, speed_rpm)) return needed;
  }
  return kNone;
}

}  // namespace drillkit::sim

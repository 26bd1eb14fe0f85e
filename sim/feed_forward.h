#pragma once

#include <optional>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
#include "sim/controller.h"

namespace drillkit::sim {

// The W at which a rock gives the R/N preset at speed N: eq. 5.2 with R = 5 N (R/N) solved
// for W, W = (5 (R/N) N^(1 - y) / K)^(1 / x).
double FeedForPresetPsi(const model::PenetrationRateLaw& law,
                        double rn_in_per_rev,
                        double speed_rpm);

// The strata feed-forward of FeedForwardSettings: the bench's column known ahead, and each
// rock's law from the model.
class FeedForward {
 public:
  FeedForward(const model::DrillModel& model,
              const model::Strata& strata,
              const ControllerSettings& settings);

  // The ceiling on the demand with the bit at `depth_ft` drilling at the measured rate and
  // speed; +infinity when no interface into a softer rock is within the lead.
  double CapPsi(double depth_ft, double rate_ft_per_hr, double speed_rpm) const;

 private:
  // The feed the layer's rock needs for the preset at `speed_rpm`, capped at the feed limit.
  double Needed(std::size_t layer, double speed_rpm) const;

  std::vector<std::optional<model::PenetrationRateLaw>> laws_;  // per layer; none: unknown
  model::Strata strata_;
  double rn_preset_in_per_rev_;
  double feed_max_psi_;
  double lead_s_;
  double depth_margin_ft_;
  double interface_sd_margin_;
};

}  // namespace drillkit::sim

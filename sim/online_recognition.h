#pragma once

#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/rock_likelihood.h"
#include "sim/controller.h"

namespace drillkit::sim {

// The rock at the bit recognised while drilling (docs/recognition.md, "On line"): the forward
// filter of the depth HMM over the model's rocks and an unknown rock, one step per controller
// sample, the chance of a change growing with the depth drilled since the last step.
class OnlineRecognizer {
 public:
  OnlineRecognizer(const model::DrillModel& model, const OnlineRecognitionSettings& settings);

  // One sample's measurements: W and P_dist in psi (P_dist NaN when not known), N, R. A
  // sample that is not drilling (R, W or N not positive) carries no evidence.
  void Update(double depth_ft, double feed_psi, double rpm, double rate_ft_per_hr, double dist_psi);

  // The believed state: an index into states(), the unknown rock (the last) until the first
  // drilling sample.
  std::size_t believed() const { return believed_; }
  double probability() const;
  const std::vector<std::string>& states() const { return states_; }
  bool IsUnknown(std::size_t state) const { return state + 1 == states_.size(); }

 private:
  OnlineRecognitionSettings settings_;
  std::vector<std::string> states_;
  std::vector<model::RockLikelihood> rocks_;
  model::UnknownRock unknown_;
  model::DepthForward forward_;
  bool scores_dist_ = true;
  bool started_ = false;
  double last_depth_ft_ = 0.0;
  std::size_t believed_ = 0;
};

}  // namespace drillkit::sim

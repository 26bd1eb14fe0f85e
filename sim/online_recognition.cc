#include "sim/online_recognition.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "model/strata.h"

namespace drillkit::sim {
namespace {

std::vector<double> Prior(std::size_t rocks, double unknown_prior) {
  std::vector<double> prior(rocks + 1, (1.0 - unknown_prior) / static_cast<double>(rocks));
  prior.back() = unknown_prior;
  return prior;
}

}  // namespace

OnlineRecognizer::OnlineRecognizer(const model::DrillModel& model,
                                   const OnlineRecognitionSettings& settings)
    : settings_(settings),
      rocks_(model::RockLikelihoods(model, settings.spreads)),
      unknown_(model::UnknownRockOf(rocks_, settings.unknown_z)),
      forward_(Prior(model.rocks.size(), settings.unknown_prior)) {
  if (model.rocks.empty()) throw Error("on-line recognition needs a model with rocks");
  for (const auto& [id, rock] : model.rocks) states_.push_back(id);
  states_.push_back(model::kUnknownRockId);
  for (const model::RockLikelihood& r : rocks_) scores_dist_ = scores_dist_ && r.has_dist;
  believed_ = states_.size() - 1;
}

void OnlineRecognizer::Update(
    double depth_ft, double feed_psi, double rpm, double rate_ft_per_hr, double dist_psi) {
  if (!(rate_ft_per_hr > 0.0) || !(feed_psi > 0.0) || !(rpm > 0.0)) return;
  const bool with_dist = scores_dist_ && dist_psi > 0.0;
  const std::vector<double> ll = model::StateLogLikelihoods(rocks_, unknown_, feed_psi, rpm,
                                                            rate_ft_per_hr, dist_psi, with_dist);
  const double drilled_ft = started_ ? std::max(depth_ft - last_depth_ft_, 0.0) : 0.0;
  forward_.Step(ll, std::exp(-drilled_ft / settings_.mean_layer_ft));
  started_ = true;
  last_depth_ft_ = depth_ft;
  const std::vector<double>& p = forward_.posterior();
  believed_ = static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
}

double OnlineRecognizer::probability() const {
  return started_ ? forward_.posterior()[believed_] : 0.0;
}

}  // namespace drillkit::sim

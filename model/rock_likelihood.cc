#include "model/rock_likelihood.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace drillkit::model {
namespace {

double Spread(const std::optional<double>& fitted, const LawSpreads& s) {
  return std::max(fitted.value_or(s.default_sd_ln), s.min_sd_ln);
}

}  // namespace

double RockLikelihood::RateZ(double w, double rpm, double rate) const {
  return (std::log(rate) - (ln_k + x * std::log(w) + y * std::log(rpm))) / rate_sd;
}

double RockLikelihood::DistZ(double w, double dist) const {
  return (std::log(dist) - (ln_a + b * std::log(w))) / dist_sd;
}

std::vector<RockLikelihood> RockLikelihoods(const DrillModel& model, const LawSpreads& spreads) {
  std::vector<RockLikelihood> out;
  for (const auto& [id, rock] : model.rocks) {
    const PenetrationRateLaw& rate = rock.penetration_rate;
    RockLikelihood r;
    r.ln_k = std::log(rate.K);
    r.x = rate.x;
    r.y = rate.y;
    r.rate_sd = Spread(rate.fit.residual_sd_ln, spreads);
    r.rate_sd_assumed = !rate.fit.residual_sd_ln;
    if (const auto& dist = rock.disturbance_pressure) {
      r.has_dist = true;
      r.ln_a = std::log(dist->a);
      r.b = dist->b;
      r.dist_sd = Spread(dist->fit.residual_sd_ln, spreads);
      r.dist_sd_assumed = !dist->fit.residual_sd_ln;
    }
    out.push_back(r);
  }
  return out;
}

UnknownRock UnknownRockOf(const std::vector<RockLikelihood>& rocks, double unknown_z) {
  double ln_rate = 0.0, ln_dist = 0.0;
  bool dist = !rocks.empty();
  for (const RockLikelihood& r : rocks) {
    ln_rate += std::log(r.rate_sd) / static_cast<double>(rocks.size());
    dist = dist && r.has_dist;
  }
  if (dist) {
    for (const RockLikelihood& r : rocks) {
      ln_dist += std::log(r.dist_sd) / static_cast<double>(rocks.size());
    }
  }
  return {std::exp(ln_rate), dist ? std::exp(ln_dist) : 0.0, unknown_z};
}

std::vector<double> StateLogLikelihoods(const std::vector<RockLikelihood>& rocks,
                                        const UnknownRock& unknown,
                                        double w,
                                        double rpm,
                                        double rate,
                                        double dist,
                                        bool with_dist) {
  std::vector<double> out(rocks.size() + 1);
  for (std::size_t r = 0; r < rocks.size(); ++r) {
    const double zr = rocks[r].RateZ(w, rpm, rate);
    out[r] = -0.5 * zr * zr - std::log(rocks[r].rate_sd);
    if (with_dist) {
      const double zd = rocks[r].DistZ(w, dist);
      out[r] += -0.5 * zd * zd - std::log(rocks[r].dist_sd);
    }
  }
  const double z2 = unknown.unknown_z * unknown.unknown_z;
  out.back() = -0.5 * z2 - std::log(unknown.rate_sd) +
               (with_dist ? -0.5 * z2 - std::log(unknown.dist_sd) : 0.0);
  return out;
}

double TransitionProbability(std::size_t i,
                             std::size_t j,
                             double stay,
                             const std::vector<double>& prior) {
  return i == j ? stay : (1.0 - stay) * prior[j] / (1.0 - prior[i]);
}

DepthForward::DepthForward(std::vector<double> prior)
    : prior_(std::move(prior)), posterior_(prior_) {}

double DepthForward::Step(const std::vector<double>& log_likelihood, double stay) {
  const std::size_t states = prior_.size();
  const double top = *std::max_element(log_likelihood.begin(), log_likelihood.end());
  std::vector<double> next(states, 0.0);
  double total = 0.0;
  for (std::size_t j = 0; j < states; ++j) {
    double in = 0.0;
    if (!started_) {
      in = prior_[j];
    } else {
      for (std::size_t i = 0; i < states; ++i) {
        in += posterior_[i] * TransitionProbability(i, j, stay, prior_);
      }
    }
    next[j] = in * std::exp(log_likelihood[j] - top);
    total += next[j];
  }
  for (double& p : next) p /= total;
  posterior_ = std::move(next);
  started_ = true;
  return total;
}

}  // namespace drillkit::model

#pragma once

#include <optional>
#include <vector>

#include "model/drill_model.h"

namespace drillkit::model {

// What rock recognition (docs/recognition.md) scores with: a rock's laws in logs with their
// residual spreads, and the forward pass of the hidden Markov model over its rocks. Shared by
// the recognition of whole logs and the simulator's on-line recognition at the loop's rate.

// The spread of a law whose model gives none (a transcribed model), and the smallest used (a
// fit to a clean synthetic log can give almost none), in ln units.
struct LawSpreads {
  double default_sd_ln = 0.1;
  double min_sd_ln = 0.02;
};

// ln R = ln K + x ln W + y ln N (eq 5.2) and ln P_dist = ln a + b ln W (table 5.4).
struct RockLikelihood {
  double ln_k = 0.0, x = 0.0, y = 0.0, rate_sd = 0.0;
  double ln_a = 0.0, b = 0.0, dist_sd = 0.0;
  bool has_dist = false;
  bool rate_sd_assumed = false, dist_sd_assumed = false;  // the default spread stood in

  double RateZ(double w, double rpm, double rate) const;
  double DistZ(double w, double dist) const;
};

// Every rock of `model`, in the model's order of rock ids.
std::vector<RockLikelihood> RockLikelihoods(const DrillModel& model, const LawSpreads& spreads);

// The unknown rock of recognition: it explains an observation as well as a law missing it by
// `unknown_z` of the rocks' typical (geometric mean) spread in each law scored.
struct UnknownRock {
  double rate_sd = 0.0, dist_sd = 0.0;
  double unknown_z = 3.0;
};
UnknownRock UnknownRockOf(const std::vector<RockLikelihood>& rocks, double unknown_z);

// The log-likelihood of each rock, then of the unknown rock, for one observation of mean W, N,
// R and, when `with_dist`, P_dist: -z^2 / 2 - ln s for each law scored.
std::vector<double> StateLogLikelihoods(const std::vector<RockLikelihood>& rocks,
                                        const UnknownRock& unknown,
                                        double w,
                                        double rpm,
                                        double rate,
                                        double dist,
                                        bool with_dist);

// The probability of moving from state i to state j between two steps: staying, or changing
// to j in proportion to its prior share among the others.
double TransitionProbability(std::size_t i,
                             std::size_t j,
                             double stay,
                             const std::vector<double>& prior);

// The forward filter: the posterior of each state given the evidence so far.
class DepthForward {
 public:
  explicit DepthForward(std::vector<double> prior);
  // One step's evidence (a log-likelihood per state) after a step whose probability of staying
  // in a state is `stay`; the first step starts from the prior. Returns the step's scale: the
  // sum before normalising, with the evidence scaled by its largest likelihood.
  double Step(const std::vector<double>& log_likelihood, double stay);
  const std::vector<double>& posterior() const { return posterior_; }
  const std::vector<double>& prior() const { return prior_; }

 private:
  std::vector<double> prior_;
  std::vector<double> posterior_;
  bool started_ = false;
};

}  // namespace drillkit::model

#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/rock_likelihood.h"
#include "model/strata.h"

namespace drillkit::regression {

// Rock recognition while drilling (docs/recognition.md): each depth interval scored against
// every rock's fitted laws, a hidden Markov model over depth with a layer-thickness prior,
// forward-backward for each interval's posterior and Viterbi for the layer column; then each
// layer's interfaces placed on the samples and its rock judged from its evidence as a whole.
struct RecognitionSettings {
  double interval_ft = 1.0;
  // The layer-thickness prior: thickness geometric in intervals with this mean, so that a
  // layer continues into the next interval with probability exp(-interval / mean).
  double mean_layer_ft = 5.0;
  // A law missing the interval by this many of its residual standard deviations, in each of
  // the laws scored, explains it as well as the unknown rock does.
  double unknown_z = 3.0;
  // The unknown rock's share of the prior, at the top of the hole and at each change of rock.
  double unknown_prior = 0.05;
  // The ln residual spread for a law whose model gives none, and the smallest used.
  model::LawSpreads spreads;
  // How far one interval's mean scatters about its own layer's law, in ln units: the
  // instruments and the rate's ripple, not the rock (whose layer-to-layer spread is the law's).
  double interval_sd_ln = 0.02;
  int min_samples = 5;  // an interval with fewer drilling samples carries no evidence
  // A layer of fewer samples, once its interfaces are placed, is the blend at an interface and
  // no layer: the rate at the 10 Hz rows is the depth FIR's difference, which reaches 16 rows
  // each side, so the rows within 33 of an interface mix both rocks.
  int min_layer_samples = 33;
  // A prior column, the neighbouring holes' strata (`recognize --strata-prior`): at each
  // interval, the share of the interval each of its layers covers, every interface spread
  // normally by its top_sd_ft but at least prior_interface_sd_ft (a neighbour's interface is
  // not this hole's), trusted with 1 - prior_doubt (the rest shared by every state alike). It
  // weighs each interval's evidence in the HMM and each layer's judgement. A layer of a rock
  // the model lacks is the unknown rock's.
  std::optional<model::Strata> strata_prior;
  double prior_doubt = 0.2;
  double prior_interface_sd_ft = 0.5;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// The state the recognition gives an interval that none of the model's laws explains.
inline constexpr const char* kUnknownRock = model::kUnknownRockId;

// One drilling sample: on bottom, the bit turning, R known and positive. W in the laws'
// unit (psi of feed pressure here), P_dist in psi, NaN where unknown.
struct DrillingSample {
  double depth_ft = 0.0;
  double w = 0.0;
  double rpm = 0.0;
  double rate_ft_per_hr = 0.0;
  double dist_psi = 0.0;
};

// One interval's means over the samples of one or more holes, and its evidence.
struct RecognizedInterval {
  double from_ft = 0.0, to_ft = 0.0;
  int samples = 0;
  double w = 0.0, rpm = 0.0, rate_ft_per_hr = 0.0, dist_psi = 0.0;  // NaN without samples
  std::vector<double> log_likelihood;  // per state; all 0 when the interval has no evidence
  // Forward-backward's posterior, each interval's evidence taken as independent, and its
  // most probable state: overconfident within a layer, whose offset from its rock's law every
  // interval shares (docs/recognition.md).
  std::vector<double> interval_posterior;
  int interval_best = 0;
  // The posterior of the layer holding the interval, from the layer's evidence as a whole,
  // and the layer's rock.
  std::vector<double> posterior;
  int best = 0;
};

struct RecognizedLayer {
  double top_ft = 0.0, bottom_ft = 0.0;
  std::string rock;         // a model rock id or kUnknownRock
  double confidence = 0.0;  // the posterior of `rock` from the layer's evidence as a whole
  int intervals = 0;
  // The standard deviation over the holes of the interface at its top (AgreedColumn); 0 from
  // one hole, and for the first layer.
  double top_sd_ft = 0.0;
};

struct Recognition {
  std::vector<std::string> states;             // the model's rock ids in order, then kUnknownRock
  bool scored_dist = false;                    // P_dist scored beside R (every rock has its law)
  std::vector<double> rate_sd_ln, dist_sd_ln;  // per rock, as used
  std::vector<RecognizedInterval> intervals;
  std::vector<RecognizedLayer> layers;
  std::vector<std::string> notes;  // one line each: the spreads assumed, intervals without data
};

// Recognises the rock column from the drilling samples of one hole, or of neighbouring holes
// on one bench (their evidence pooled per interval). `model` has its laws in the samples' W
// unit. Throws drillkit::Error when no sample is given or the model has no rock.
Recognition RecognizeRock(const model::DrillModel& model,
                          const std::vector<std::vector<DrillingSample>>& holes,
                          const RecognitionSettings& settings = {});

// The bench's column from neighbouring holes each recognised alone, where they agree on the
// rocks and their order: each interface at its mean depth over the holes with its standard
// deviation (top_sd_ft), each layer's confidence the least of the holes'. None when fewer than
// two holes are given or their columns differ.
std::optional<std::vector<RecognizedLayer>> AgreedColumn(const std::vector<Recognition>& holes);

// The HMM alone, for tests and other evidence: log_likelihood[t][s] of each interval and
// state, the prior share of each state, the probability of staying in a state from one
// interval to the next. Posteriors per interval, and the Viterbi path.
struct HmmResult {
  std::vector<std::vector<double>> posterior;
  std::vector<int> path;
};
HmmResult RunDepthHmm(const std::vector<std::vector<double>>& log_likelihood,
                      const std::vector<double>& prior,
                      double stay_probability);

}  // namespace drillkit::regression

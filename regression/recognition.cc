#include "regression/recognition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "core/error.h"
#include "core/number_format.h"
#include "core/settings_check.h"
#include "model/rock_likelihood.h"

namespace drillkit::regression {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using ScoredRock = model::RockLikelihood;

// Sums of one hole's samples in one interval.
struct Sums {
  int samples = 0, dist_samples = 0;
  double w = 0.0, rpm = 0.0, rate = 0.0, dist = 0.0;

  void Add(const DrillingSample& d) {
    ++samples;
    w += d.w;
    rpm += d.rpm;
    rate += d.rate_ft_per_hr;
    if (std::isfinite(d.dist_psi) && d.dist_psi > 0.0) {
      ++dist_samples;
      dist += d.dist_psi;
    }
  }
};

double Mean(double sum, int count) {
  return count > 0 ? sum / count : kNaN;
}

// Sums of ln residuals (ln R less each rock's law, ln P_dist less its law) over the interval
// means of one or more holes.
struct Residuals {
  explicit Residuals(std::size_t rocks) : rate(rocks, 0.0), dist(rocks, 0.0) {}
  std::vector<double> rate, dist;
  int rate_count = 0, dist_count = 0;

  void Add(const Residuals& o) {
    for (std::size_t r = 0; r < rate.size(); ++r) {
      rate[r] += o.rate[r];
      dist[r] += o.dist[r];
    }
    rate_count += o.rate_count;
    dist_count += o.dist_count;
  }
};

// One law's evidence from a layer's mean residual e over n interval means: the layer's own
// offset from its rock's law has the law's spread s, shared by all its intervals, and each
// interval's mean scatters about the layer by interval_sd. So e ~ N(0, s^2 + interval_sd^2/n).
double LayerLogLikelihood(double e, double sd, double interval_sd, int n) {
  const double variance = sd * sd + interval_sd * interval_sd / n;
  return -0.5 * e * e / variance - 0.5 * std::log(variance);
}

// The refined depth of the interface between states `above` and `below` among `window`'s
// samples (sorted by depth): the split that least squares the residuals, each side against
// its law's spread. The unknown rock costs unknown_z^2 a law a sample, as it scores an
// interval. NaN when the window holds fewer than two samples.
double SplitDepth(const std::vector<const DrillingSample*>& window,
                  int above,
                  int below,
                  int unknown,
                  const std::vector<ScoredRock>& rocks,
                  bool scored_dist,
                  double unknown_z) {
  const std::size_t n = window.size();
  if (n < 2) return kNaN;
  // Cost of the first i samples (the last i with `reverse`) as `state`, for every i.
  auto prefix_cost = [&](int state, bool reverse) {
    std::vector<double> cost(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const DrillingSample& d = *window[reverse ? n - 1 - i : i];
      const bool with_dist = scored_dist && std::isfinite(d.dist_psi) && d.dist_psi > 0.0;
      double c = 0.0;
      if (state == unknown) {
        c = unknown_z * unknown_z * (with_dist ? 2.0 : 1.0);
      } else {
        const ScoredRock& r = rocks[static_cast<std::size_t>(state)];
        const double z = r.RateZ(d.w, d.rpm, d.rate_ft_per_hr);
        c = z * z;
        if (with_dist) {
          const double zd = r.DistZ(d.w, d.dist_psi);
          c += zd * zd;
        }
      }
      cost[i + 1] = cost[i] + c;
    }
    return cost;
  };
  const std::vector<double> top = prefix_cost(above, false);
  const std::vector<double> bottom = prefix_cost(below, true);
  std::size_t best = 1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < n; ++i) {
    const double c = top[i] + bottom[n - i];
    if (c < best_cost) {
      best_cost = c;
      best = i;
    }
  }
  return 0.5 * (window[best - 1]->depth_ft + window[best]->depth_ft);
}

}  // namespace

void RecognitionSettings::Validate() const {
  SettingsCheck("recognition")
      .Positive(interval_ft, "interval_ft")
      .Positive(mean_layer_ft, "mean_layer_ft")
      .Positive(unknown_z, "unknown_z")
      .That(unknown_prior > 0.0 && unknown_prior < 1.0, "unknown_prior", "a share in (0, 1)")
      .Positive(spreads.default_sd_ln, "default_sd_ln")
      .Positive(spreads.min_sd_ln, "min_sd_ln")
      .Positive(interval_sd_ln, "interval_sd_ln")
      .That(min_samples >= 1, "min_samples", "at least 1")
      .That(min_layer_samples >= 1, "min_layer_samples", "at least 1")
      .That(prior_doubt > 0.0 && prior_doubt <= 1.0, "prior_doubt", "a share in (0, 1]")
      .Positive(prior_interface_sd_ft, "prior_interface_sd_ft");
}

HmmResult RunDepthHmm(const std::vector<std::vector<double>>& log_likelihood,
                      const std::vector<double>& prior,
                      double stay_probability) {
  const std::size_t steps = log_likelihood.size();
  const std::size_t states = prior.size();
  HmmResult out;
  if (steps == 0) return out;
  std::vector<double> change(states * states, 0.0);
  for (std::size_t i = 0; i < states; ++i) {
    for (std::size_t j = 0; j < states; ++j) {
      change[i * states + j] = model::TransitionProbability(i, j, stay_probability, prior);
    }
  }
  // Emissions scaled by each interval's largest likelihood; the scale cancels in the
  // normalised forward and backward passes.
  std::vector<double> emission(steps * states);
  for (std::size_t t = 0; t < steps; ++t) {
    const double top = *std::max_element(log_likelihood[t].begin(), log_likelihood[t].end());
    for (std::size_t s = 0; s < states; ++s) {
      emission[t * states + s] = std::exp(log_likelihood[t][s] - top);
    }
  }
  std::vector<double> alpha(steps * states), beta(steps * states, 1.0), scale(steps);
  model::DepthForward forward(prior);
  for (std::size_t t = 0; t < steps; ++t) {
    scale[t] = forward.Step(log_likelihood[t], stay_probability);
    std::copy(forward.posterior().begin(), forward.posterior().end(), alpha.begin() + t * states);
  }
  for (std::size_t t = steps - 1; t-- > 0;) {
    for (std::size_t i = 0; i < states; ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < states; ++j) {
        sum += change[i * states + j] * emission[(t + 1) * states + j] * beta[(t + 1) * states + j];
      }
      beta[t * states + i] = sum / scale[t + 1];
    }
  }
  out.posterior.assign(steps, std::vector<double>(states));
  for (std::size_t t = 0; t < steps; ++t) {
    double total = 0.0;
    for (std::size_t s = 0; s < states; ++s) {
      out.posterior[t][s] = alpha[t * states + s] * beta[t * states + s];
      total += out.posterior[t][s];
    }
    for (double& p : out.posterior[t]) p /= total;
  }
  // Viterbi in logs.
  std::vector<double> delta(states), next(states);
  std::vector<int> from(steps * states, 0);
  for (std::size_t s = 0; s < states; ++s) delta[s] = std::log(prior[s]) + log_likelihood[0][s];
  for (std::size_t t = 1; t < steps; ++t) {
    for (std::size_t j = 0; j < states; ++j) {
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < states; ++i) {
        const double v = delta[i] + std::log(change[i * states + j]);
        if (v > best) {
          best = v;
          from[t * states + j] = static_cast<int>(i);
        }
      }
      next[j] = best + log_likelihood[t][j];
    }
    delta.swap(next);
  }
  out.path.assign(steps, 0);
  out.path[steps - 1] =
      static_cast<int>(std::max_element(delta.begin(), delta.end()) - delta.begin());
  for (std::size_t t = steps - 1; t > 0; --t) {
    out.path[t - 1] = from[t * states + static_cast<std::size_t>(out.path[t])];
  }
  return out;
}

namespace {

// The prior column's share of each state over [from_ft, to_ft] (the mean of five points
// across it), trusted with 1 - prior_doubt: a layer holds depth d with probability
// Phi((d - top) / sd_top) - Phi((d - bottom) / sd_bottom), each interface spread by the lower
// layer's top_sd_ft, at least prior_interface_sd_ft; the column's ends are open.
std::vector<double> ColumnPrior(const model::Strata& column,
                                const std::vector<std::string>& states,
                                double from_ft,
                                double to_ft,
                                const RecognitionSettings& settings) {
  const std::vector<model::Layer>& layers = column.layers();
  const auto below = [&](double depth_ft, std::size_t l) {  // P(interface l above depth_ft)
    if (l == 0) return 1.0;
    if (l == layers.size()) return 0.0;
    const double sd = std::max(layers[l].top_sd_ft, settings.prior_interface_sd_ft);
    return 0.5 * std::erfc(-(depth_ft - layers[l].top_ft) / (sd * std::sqrt(2.0)));
  };
  std::vector<double> share(states.size(), 0.0);
  for (int k = 0; k < 5; ++k) {
    const double d = from_ft + (to_ft - from_ft) * (k + 0.5) / 5.0;
    for (std::size_t l = 0; l < layers.size(); ++l) {
      const auto at = std::find(states.begin(), states.end(), layers[l].rock_id);
      const std::size_t state = at == states.end() ? states.size() - 1 : at - states.begin();
      share[state] += (below(d, l) - below(d, l + 1)) / 5.0;
    }
  }
  double total = 0.0;
  for (const double q : share) total += q;
  const double doubt = settings.prior_doubt / static_cast<double>(states.size());
  for (double& q : share) q = (1.0 - settings.prior_doubt) * q / total + doubt;
  return share;
}

}  // namespace

Recognition RecognizeRock(const model::DrillModel& model,
                          const std::vector<std::vector<DrillingSample>>& holes,
                          const RecognitionSettings& settings) {
  settings.Validate();
  if (model.rocks.empty()) throw Error("the model has no rock to recognise");
  Recognition out;
  const std::vector<ScoredRock> rocks = model::RockLikelihoods(model, settings.spreads);
  std::vector<std::string> assumed;
  out.scored_dist = true;
  std::size_t r_index = 0;
  for (const auto& [id, rock] : model.rocks) {
    const ScoredRock& r = rocks[r_index++];
    out.states.push_back(id);
    if (r.rate_sd_assumed) assumed.push_back(id + " R");
    if (r.dist_sd_assumed) assumed.push_back(id + " P_dist");
    out.scored_dist = out.scored_dist && r.has_dist;
    out.rate_sd_ln.push_back(r.rate_sd);
    out.dist_sd_ln.push_back(r.has_dist ? r.dist_sd : kNaN);
  }
  out.states.push_back(kUnknownRock);
  const int unknown = static_cast<int>(rocks.size());
  const std::size_t state_count = out.states.size();
  if (!assumed.empty()) {
    std::string list;
    for (const std::string& a : assumed) list += (list.empty() ? "" : ", ") + a;
    const std::size_t laws = rocks.size() * (out.scored_dist ? 2 : 1);
    out.notes.push_back("the model gives no residual spread for " +
                        (assumed.size() == laws ? std::string("any law") : list) + ": ln spread " +
                        Significant(settings.spreads.default_sd_ln) + " assumed");
  }
  if (!out.scored_dist) {
    out.notes.push_back("P_dist not scored: a rock of the model has no disturbance-pressure law");
  }
  const model::UnknownRock unknown_rock = model::UnknownRockOf(rocks, settings.unknown_z);

  double top_ft = std::numeric_limits<double>::infinity();
  double bottom_ft = -top_ft;
  for (const auto& hole : holes) {
    for (const DrillingSample& d : hole) {
      top_ft = std::min(top_ft, d.depth_ft);
      bottom_ft = std::max(bottom_ft, d.depth_ft);
    }
  }
  if (!(bottom_ft > top_ft)) {
    throw Error("no depth drilled: the logs hold no drilling samples over a depth range");
  }
  const double interval = settings.interval_ft;
  const auto first = static_cast<long>(std::floor(top_ft / interval));
  const auto count = static_cast<std::size_t>(std::floor(bottom_ft / interval) - first) + 1;
  auto index_of = [&](double depth_ft) {
    const long k = static_cast<long>(std::floor(depth_ft / interval)) - first;
    return static_cast<std::size_t>(std::clamp(k, 0L, static_cast<long>(count) - 1));
  };

  out.intervals.resize(count);
  std::vector<std::vector<double>> log_likelihood(count, std::vector<double>(state_count, 0.0));
  std::vector<Sums> pooled(count);
  // Each interval's ln residuals against every rock, summed over the holes that score it,
  // for the layers' evidence below.
  std::vector<Residuals> residuals(count, Residuals(rocks.size()));
  for (const auto& hole : holes) {
    std::vector<Sums> sums(count);
    for (const DrillingSample& d : hole) sums[index_of(d.depth_ft)].Add(d);
    for (std::size_t t = 0; t < count; ++t) {
      const Sums& s = sums[t];
      Sums& p = pooled[t];
      p.samples += s.samples;
      p.dist_samples += s.dist_samples;
      p.w += s.w;
      p.rpm += s.rpm;
      p.rate += s.rate;
      p.dist += s.dist;
      if (s.samples < settings.min_samples) continue;
      const double w = s.w / s.samples, rpm = s.rpm / s.samples, rate = s.rate / s.samples;
      const bool with_dist = out.scored_dist && s.dist_samples >= settings.min_samples;
      const double dist = with_dist ? s.dist / s.dist_samples : kNaN;
      Residuals& e = residuals[t];
      ++e.rate_count;
      if (with_dist) ++e.dist_count;
      for (std::size_t r = 0; r < rocks.size(); ++r) {
        e.rate[r] += rocks[r].RateZ(w, rpm, rate) * rocks[r].rate_sd;
        if (with_dist) e.dist[r] += rocks[r].DistZ(w, dist) * rocks[r].dist_sd;
      }
      const std::vector<double> ll =
          model::StateLogLikelihoods(rocks, unknown_rock, w, rpm, rate, dist, with_dist);
      for (std::size_t k = 0; k < state_count; ++k) log_likelihood[t][k] += ll[k];
    }
  }

  std::vector<double> prior(state_count,
                            (1.0 - settings.unknown_prior) / static_cast<double>(rocks.size()));
  prior[static_cast<std::size_t>(unknown)] = settings.unknown_prior;
  // The prior column weighs each interval's evidence (the HMM's; the table keeps the laws'
  // own).
  std::vector<std::vector<double>> column_prior;
  std::vector<std::vector<double>> evidence = log_likelihood;
  if (settings.strata_prior) {
    std::vector<std::string> outside;
    for (const model::Layer& layer : settings.strata_prior->layers()) {
      if (!model.rocks.contains(layer.rock_id) && layer.rock_id != kUnknownRock &&
          std::find(outside.begin(), outside.end(), layer.rock_id) == outside.end()) {
        outside.push_back(layer.rock_id);
      }
    }
    std::string named;
    for (const std::string& rock : outside) named += ", " + rock + " (not in the model: unknown)";
    out.notes.push_back("strata prior: " + std::to_string(settings.strata_prior->layers().size()) +
                        " layers, trusted with " + Significant(1.0 - settings.prior_doubt) +
                        ", interfaces spread at least " +
                        Significant(settings.prior_interface_sd_ft) + " ft" + named);
    for (std::size_t t = 0; t < count; ++t) {
      const double from_ft = static_cast<double>(first + static_cast<long>(t)) * interval;
      column_prior.push_back(
          ColumnPrior(*settings.strata_prior, out.states, from_ft, from_ft + interval, settings));
      for (std::size_t k = 0; k < state_count; ++k) {
        evidence[t][k] += std::log(column_prior[t][k]);
      }
    }
  }
  const HmmResult hmm = RunDepthHmm(evidence, prior, std::exp(-interval / settings.mean_layer_ft));

  int empty = 0;
  for (std::size_t t = 0; t < count; ++t) {
    RecognizedInterval& r = out.intervals[t];
    const Sums& p = pooled[t];
    r.from_ft = static_cast<double>(first + static_cast<long>(t)) * interval;
    r.to_ft = r.from_ft + interval;
    r.samples = p.samples;
    r.w = Mean(p.w, p.samples);
    r.rpm = Mean(p.rpm, p.samples);
    r.rate_ft_per_hr = Mean(p.rate, p.samples);
    r.dist_psi = Mean(p.dist, p.dist_samples);
    r.log_likelihood = log_likelihood[t];
    r.interval_posterior = hmm.posterior[t];
    r.interval_best = static_cast<int>(
        std::max_element(r.interval_posterior.begin(), r.interval_posterior.end()) -
        r.interval_posterior.begin());
    if (p.samples < settings.min_samples) ++empty;
  }
  if (empty > 0) {
    out.notes.push_back(std::to_string(empty) + " of " + std::to_string(count) +
                        " intervals hold fewer than " + std::to_string(settings.min_samples) +
                        " drilling samples: the prior alone carries them");
  }

  // Runs of Viterbi's column, then each interface moved to where the samples change law.
  std::vector<std::size_t> starts = {0};
  for (std::size_t t = 1; t < count; ++t) {
    if (hmm.path[t] != hmm.path[t - 1]) starts.push_back(t);
  }
  std::vector<const DrillingSample*> all;
  for (const auto& hole : holes) {
    for (const DrillingSample& d : hole) all.push_back(&d);
  }
  std::sort(all.begin(), all.end(), [](const DrillingSample* a, const DrillingSample* b) {
    return a->depth_ft < b->depth_ft;
  });
  auto samples_before = [&](double depth_ft) {
    return std::lower_bound(all.begin(), all.end(), depth_ft,
                            [](const DrillingSample* d, double v) { return d->depth_ft < v; });
  };
  struct Run {
    std::size_t begin, end;  // its intervals
    int state;
    double top_ft, bottom_ft;
  };
  std::vector<Run> runs;
  double run_top = top_ft;
  for (std::size_t l = 0; l < starts.size(); ++l) {
    const std::size_t begin = starts[l];
    const std::size_t end = l + 1 < starts.size() ? starts[l + 1] : count;
    const int state = hmm.path[begin];
    double run_bottom = bottom_ft;
    if (end < count) {
      const double edge = out.intervals[end].from_ft;
      const double low = std::max(run_top, edge - interval);
      const double high = edge + interval;
      const double split =
          SplitDepth({samples_before(low), samples_before(high)}, state, hmm.path[end], unknown,
                     rocks, out.scored_dist, settings.unknown_z);
      run_bottom = std::isfinite(split) && split > run_top ? split
                   : edge > run_top                        ? edge
                                    : 0.5 * (run_top + out.intervals[end].to_ft);
    }
    runs.push_back({begin, end, state, run_top, run_bottom});
    run_top = run_bottom;
  }
  // A run left with fewer than min_layer_samples samples once its interfaces are placed (the
  // blend at an interface, fitting neither side) is no layer: its neighbours meet in its middle.
  for (std::size_t l = 0; l < runs.size() && runs.size() > 1;) {
    Run& run = runs[l];
    if (samples_before(run.bottom_ft) - samples_before(run.top_ft) >= settings.min_layer_samples) {
      ++l;
      continue;
    }
    const double middle = 0.5 * (run.top_ft + run.bottom_ft);
    if (l > 0) {
      runs[l - 1].bottom_ft = l + 1 < runs.size() ? middle : run.bottom_ft;
      runs[l - 1].end = run.end;
    }
    if (l + 1 < runs.size()) {
      runs[l + 1].top_ft = l > 0 ? middle : run.top_ft;
      if (l == 0) runs[l + 1].begin = run.begin;
    }
    runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(l));
  }
  for (const Run& run : runs) {
    const std::size_t begin = run.begin, end = run.end;
    const double layer_top = run.top_ft, layer_bottom = run.bottom_ft;
    RecognizedLayer layer;
    layer.top_ft = layer_top;
    layer.bottom_ft = layer_bottom;
    layer.intervals = static_cast<int>(end - begin);
    // The layer's evidence: the intervals wholly inside it (all of its run when none is).
    Residuals e(rocks.size());
    for (std::size_t t = begin; t < end; ++t) {
      if (out.intervals[t].from_ft >= layer_top && out.intervals[t].to_ft <= layer_bottom) {
        e.Add(residuals[t]);
      }
    }
    if (e.rate_count == 0) {
      for (std::size_t t = begin; t < end; ++t) e.Add(residuals[t]);
    }
    // The layer's prior: the thickness prior's shares, times the prior column's over the
    // layer's intervals.
    std::vector<double> layer_prior = prior;
    if (!column_prior.empty()) {
      double total = 0.0;
      for (std::size_t k = 0; k < state_count; ++k) {
        double mean = 0.0;
        for (std::size_t t = begin; t < end; ++t) mean += column_prior[t][k];
        layer_prior[k] *= mean / static_cast<double>(end - begin);
        total += layer_prior[k];
      }
      for (double& p : layer_prior) p /= total;
    }
    std::vector<double> posterior(state_count);
    if (e.rate_count == 0) {
      posterior = layer_prior;
    } else {
      std::vector<double> ll(state_count, 0.0);
      const double unknown_rate = unknown_rock.rate_sd;
      const double unknown_dist = unknown_rock.dist_sd;
      for (std::size_t r = 0; r < rocks.size(); ++r) {
        ll[r] = LayerLogLikelihood(e.rate[r] / e.rate_count, rocks[r].rate_sd,
                                   settings.interval_sd_ln, e.rate_count);
        if (e.dist_count > 0) {
          ll[r] += LayerLogLikelihood(e.dist[r] / e.dist_count, rocks[r].dist_sd,
                                      settings.interval_sd_ln, e.dist_count);
        }
      }
      // The unknown rock: a law missing the layer by unknown_z of its typical spread.
      ll[static_cast<std::size_t>(unknown)] =
          LayerLogLikelihood(settings.unknown_z * unknown_rate, unknown_rate,
                             settings.interval_sd_ln, e.rate_count) +
          (e.dist_count > 0 ? LayerLogLikelihood(settings.unknown_z * unknown_dist, unknown_dist,
                                                 settings.interval_sd_ln, e.dist_count)
                            : 0.0);
      const double top = *std::max_element(ll.begin(), ll.end());
      double total = 0.0;
      for (std::size_t k = 0; k < state_count; ++k) {
        posterior[k] = layer_prior[k] * std::exp(ll[k] - top);
        total += posterior[k];
      }
      for (double& p : posterior) p /= total;
    }
    const auto chosen = static_cast<std::size_t>(
        std::max_element(posterior.begin(), posterior.end()) - posterior.begin());
    layer.rock = out.states[chosen];
    layer.confidence = posterior[chosen];
    for (std::size_t t = begin; t < end; ++t) {
      RecognizedInterval& r = out.intervals[t];
      r.posterior = posterior;
      r.best = static_cast<int>(chosen);
    }
    // A layer given the rock of the one above joins it.
    if (!out.layers.empty() && out.layers.back().rock == layer.rock) {
      RecognizedLayer& above = out.layers.back();
      const double above_ft = above.bottom_ft - above.top_ft;
      const double this_ft = layer.bottom_ft - layer.top_ft;
      above.confidence =
          (above.confidence * above_ft + layer.confidence * this_ft) / (above_ft + this_ft);
      above.bottom_ft = layer.bottom_ft;
      above.intervals += layer.intervals;
    } else {
      out.layers.push_back(layer);
    }
  }
  return out;
}

std::optional<std::vector<RecognizedLayer>> AgreedColumn(const std::vector<Recognition>& holes) {
  if (holes.size() < 2) return std::nullopt;
  const std::vector<RecognizedLayer>& first = holes.front().layers;
  for (const Recognition& h : holes) {
    if (h.layers.size() != first.size()) return std::nullopt;
    for (std::size_t l = 0; l < first.size(); ++l) {
      if (h.layers[l].rock != first[l].rock) return std::nullopt;
    }
  }
  const auto n = static_cast<double>(holes.size());
  std::vector<RecognizedLayer> out = first;
  for (std::size_t l = 0; l < out.size(); ++l) {
    double top = 0.0, bottom = 0.0, confidence = 1.0;
    int intervals = 0;
    for (const Recognition& h : holes) {
      top += h.layers[l].top_ft / n;
      bottom += h.layers[l].bottom_ft / n;
      confidence = std::min(confidence, h.layers[l].confidence);
      intervals += h.layers[l].intervals;
    }
    double squares = 0.0;
    for (const Recognition& h : holes) squares += std::pow(h.layers[l].top_ft - top, 2);
    out[l].top_ft = top;
    out[l].bottom_ft = bottom;
    out[l].confidence = confidence;
    out[l].intervals = intervals;
    out[l].top_sd_ft = l == 0 ? 0.0 : std::sqrt(squares / (n - 1.0));
  }
  // Adjacent layers meet: the mean bottom of one is the mean top of the next.
  for (std::size_t l = 0; l + 1 < out.size(); ++l) out[l].bottom_ft = out[l + 1].top_ft;
  return out;
}

}  // namespace drillkit::regression

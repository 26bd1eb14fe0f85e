#include "control/tune.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "control/loop.h"
#include "core/number_format.h"
#include "core/parallel.h"
#include "core/settings_check.h"
#include "sim/run_summary.h"

namespace drillkit::control {
namespace {

constexpr double kRnErrorTolerance = 0.01;
constexpr double kOvershootTolerance = 0.05;
constexpr double kProtOverTolerance_s = 1.0;
constexpr double kStallTolerance_s = 1.0;
constexpr double kRateLostTolerance = 0.02;
// A run meets its targets only if it keeps the rate within 5 % of what the constraints allow
// (the steady operating points' rate): a loop that holds R/N by drilling slowly does not.
constexpr double kRateLostTarget = 0.05;
constexpr double kFeedSwingTolerance_psi = 50.0;
constexpr double kSettledTolerance = 0.02;

}  // namespace

sim::ControllerSettings WithGains(sim::ControllerSettings controller,
                                  sim::ControllerKind kind,
                                  const Gains& gains) {
  controller.kind = kind;
  controller.rn_loop.kp = gains.kp;
  controller.rn_loop.ki = gains.ki;
  controller.rn_loop.kv = gains.kv;
  return controller;
}

SteadyPoints::SteadyPoints(const model::DrillModel& model, const sim::Scenario& scenario) {
  std::vector<double> speeds = {scenario.schedule.initial_rpm()};
  for (const sim::RpmStep& step : scenario.schedule.steps()) speeds.push_back(step.rpm);
  for (const model::Layer& layer : scenario.strata.layers()) {
    for (const double rpm : speeds) {
      const auto key = std::make_pair(layer.rock_id, rpm);
      if (points_.contains(key)) continue;
      points_.emplace(
          key, FindOperatingPoint(model, layer.rock_id, rpm, scenario.controller, scenario.plant));
    }
  }
}

const OperatingPoint& SteadyPoints::At(const std::string& rock_id, double rpm_setpoint) const {
  return points_.at(std::make_pair(rock_id, rpm_setpoint));
}

CaseCost ScoreRun(const SteadyPoints& points,
                  const sim::Scenario& scenario,
                  const sim::SimulationResult& result,
                  const CostWeights& weights) {
  CaseCost c;
  c.scenario = scenario.name;
  c.simulated_s = result.end_time_s;
  const sim::ControllerSettings& controller = scenario.controller;
  const double preset = controller.rn_preset_in_per_rev;
  const double period_s = controller.period_s;
  const auto& layers = scenario.strata.layers();

  double error_sum = 0.0;
  long error_count = 0;
  double ideal_rate_sum = 0.0;
  double lost_rate_sum = 0.0;
  std::map<std::size_t, double> over_s;  // by layer
  double stalled_s = 0.0;                // the current stretch of stalled feed
  const std::size_t first_layer = result.samples.empty() ? 0 : result.samples.front().layer;
  for (const sim::Sample& s : result.samples) {
    if (s.layer == first_layer && s.time_s < weights.judge_from_s) continue;
    const OperatingPoint& point = points.At(layers[s.layer].rock_id, s.rpm_setpoint);
    if (point.mode == OperatingMode::kPenetrationPerRev &&
        s.mode == sim::Mode::kPenetrationPerRev) {
      error_sum += std::abs(s.rn_in_per_rev - preset);
      ++error_count;
    }
    c.overshoot_in_per_rev = std::max(c.overshoot_in_per_rev, s.rn_in_per_rev - preset);
    if (s.rot_psi > controller.rot_max_psi) over_s[s.layer] += period_s;
    const bool stalled = s.feed_demand_psi <= controller.feed_min_psi && s.rn_in_per_rev < preset;
    stalled_s = stalled ? stalled_s + period_s : 0.0;
    c.stall_s = std::max(c.stall_s, stalled_s);
    ideal_rate_sum += point.rate_ft_per_hr;
    lost_rate_sum += std::max(0.0, point.rate_ft_per_hr - s.rate_ft_per_hr);
  }
  c.rn_error_in_per_rev = error_count > 0 ? error_sum / static_cast<double>(error_count) : 0.0;
  for (const auto& [layer, seconds] : over_s) c.prot_over_s = std::max(c.prot_over_s, seconds);
  c.rate_lost_fraction = ideal_rate_sum > 0.0 ? lost_rate_sum / ideal_rate_sum : 0.0;

  const sim::RunSummary summary = sim::Summarize(result, scenario.strata);
  for (const sim::LayerSummary& layer : summary.layers) {
    if (layer.exit_time_s - layer.enter_time_s < weights.min_settling_s) continue;
    c.feed_ptp_psi = std::max(c.feed_ptp_psi, layer.feed_ptp_psi);
    // Where the layer's steady state regulates R/N, the settled R/N must reach the preset.
    const double rpm = scenario.schedule.RpmAt(layer.exit_time_s, layer.bottom_ft);
    if (points.At(layer.rock_id, rpm).mode == OperatingMode::kPenetrationPerRev) {
      c.settled_error_in_per_rev =
          std::max(c.settled_error_in_per_rev, std::abs(layer.settled_rn_in_per_rev - preset));
    }
  }
  const double swing = c.feed_ptp_psi / kFeedSwingTolerance_psi;
  const double settled = c.settled_error_in_per_rev / kSettledTolerance;
  c.cost = weights.rn_error * c.rn_error_in_per_rev / kRnErrorTolerance +
           weights.overshoot * c.overshoot_in_per_rev / kOvershootTolerance +
           weights.prot_over * c.prot_over_s / kProtOverTolerance_s +
           weights.stall * c.stall_s / kStallTolerance_s +
           weights.rate_lost * c.rate_lost_fraction / kRateLostTolerance +
           weights.oscillation * swing * swing + weights.settled_error * settled * settled;
  c.meets_targets = MissedTargets(c).empty();
  return c;
}

std::vector<Miss> MissedTargets(const CaseCost& c) {
  std::vector<Miss> missed;
  if (!(c.feed_ptp_psi < kFeedSwingTolerance_psi)) {
    missed.push_back({"settled feed swing", Fixed(c.feed_ptp_psi, 0) + " psi (< 50)"});
  }
  if (!(c.settled_error_in_per_rev <= kSettledTolerance)) {
    missed.push_back(
        {"settled R/N off the preset", Fixed(c.settled_error_in_per_rev, 3) + " in/rev (<= 0.02)"});
  }
  if (!(c.prot_over_s <= kProtOverTolerance_s)) {
    missed.push_back({"P_rot over its maximum", Fixed(c.prot_over_s, 1) + " s (<= 1)"});
  }
  if (!(c.stall_s <= kStallTolerance_s)) {
    missed.push_back({"feed stalled", Fixed(c.stall_s, 1) + " s (<= 1)"});
  }
  if (!(c.rate_lost_fraction <= kRateLostTarget)) {
    missed.push_back({"rate lost", Fixed(100.0 * c.rate_lost_fraction, 1) + " % (<= 5)"});
  }
  return missed;
}

std::vector<TuneCase> CasesOnTheModel(const model::DrillModel& model,
                                      const std::vector<sim::Scenario>& scenarios) {
  std::vector<TuneCase> cases;
  for (const sim::Scenario& scenario : scenarios) cases.push_back({scenario, model, ""});
  return cases;
}

Evaluator::Evaluator(const model::DrillModel& model,
                     std::vector<TuneCase> cases,
                     sim::ControllerKind kind,
                     const CostWeights& weights,
                     int threads)
    : model_(model),
      cases_(std::move(cases)),
      weights_((weights.Validate(), weights)),
      threads_(threads) {
  for (TuneCase& c : cases_) {
    c.scenario.controller.kind = kind;
    points_.emplace_back(c.plant, c.scenario);
  }
}

Evaluation Evaluator::operator()(const Gains& gains) const {
  Evaluation evaluation;
  evaluation.gains = gains;
  evaluation.cases.resize(cases_.size());
  ForEachIndex(cases_.size(), threads_, [&](std::size_t i) {
    sim::Scenario scenario = cases_[i].scenario;
    scenario.controller = WithGains(scenario.controller, scenario.controller.kind, gains);
    evaluation.cases[i] =
        ScoreRun(points_[i], scenario, sim::Simulate(cases_[i].plant, model_, scenario), weights_);
  });
  for (const CaseCost& c : evaluation.cases) {
    evaluation.cost += c.cost / static_cast<double>(cases_.size());
  }
  return evaluation;
}

Evaluation Evaluate(const model::DrillModel& model,
                    const std::vector<sim::Scenario>& scenarios,
                    sim::ControllerKind kind,
                    const Gains& gains,
                    const CostWeights& weights,
                    int threads) {
  return Evaluator(model, CasesOnTheModel(model, scenarios), kind, weights, threads)(gains);
}

TuneResult Tune(const model::DrillModel& model,
                std::vector<TuneCase> cases,
                const TuneSettings& settings,
                const std::function<void(const Evaluation&, int)>& progress) {
  settings.Validate();
  TuneResult result;
  result.best.cost = std::numeric_limits<double>::infinity();
  const Evaluator evaluator(model, std::move(cases), settings.kind, settings.weights,
                            settings.threads);
  const auto evaluate = [&](const Gains& gains) {
    Evaluation e = evaluator(gains);
    ++result.evaluations;
    result.simulations += static_cast<long>(evaluator.size());
    if (progress) progress(e, result.evaluations);
    if (e.cost < result.best.cost) result.best = e;
    return e.cost;
  };
  for (const double kp : settings.kp_grid) {
    for (const double ki : settings.ki_grid) {
      for (const double kv : settings.kv_grid) evaluate({kp, ki, kv});
    }
  }

  // Nelder-Mead over p = (ln kp, ln ki, kv / 50), kv held >= 0.
  using Point = std::array<double, 3>;
  const auto to_gains = [](const Point& p) {
    return Gains{std::exp(p[0]), std::exp(p[1]), std::max(0.0, 50.0 * p[2])};
  };
  const Gains start = result.best.gains;
  const Point origin{std::log(start.kp), std::log(start.ki), start.kv / 50.0};
  const int budget = result.evaluations + settings.refine_evaluations;
  // Past the budget a point is not run and counts as worst, which ends the search.
  const auto refine = [&](const Gains& gains) {
    return result.evaluations < budget ? evaluate(gains) : std::numeric_limits<double>::infinity();
  };
  std::vector<std::pair<double, Point>> simplex{{result.best.cost, origin}};
  for (std::size_t axis = 0; axis < 3 && result.evaluations < budget; ++axis) {
    Point p = origin;
    p[axis] += axis == 2 ? 1.0 : std::log(1.5);
    simplex.push_back({refine(to_gains(p)), p});
  }
  while (simplex.size() == 4 && result.evaluations < budget) {
    std::sort(simplex.begin(), simplex.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    Point centroid{};
    for (int i = 0; i < 3; ++i) {
      for (std::size_t k = 0; k < 3; ++k)
        centroid[k] += simplex[static_cast<std::size_t>(i)].second[k] / 3.0;
    }
    const auto along = [&](double t) {
      Point p;
      for (std::size_t k = 0; k < 3; ++k)
        p[k] = centroid[k] + t * (simplex[3].second[k] - centroid[k]);
      return p;
    };
    const Point reflected = along(-1.0);
    const double reflected_cost = refine(to_gains(reflected));
    if (reflected_cost < simplex[0].first) {
      const Point expanded = along(-2.0);
      const double expanded_cost = refine(to_gains(expanded));
      simplex[3] = expanded_cost < reflected_cost ? std::make_pair(expanded_cost, expanded)
                                                  : std::make_pair(reflected_cost, reflected);
    } else if (reflected_cost < simplex[2].first) {
      simplex[3] = {reflected_cost, reflected};
    } else {
      const Point contracted = along(reflected_cost < simplex[3].first ? -0.5 : 0.5);
      const double contracted_cost = refine(to_gains(contracted));
      if (contracted_cost < std::min(reflected_cost, simplex[3].first)) {
        simplex[3] = {contracted_cost, contracted};
      } else {
        // Shrink towards the best point.
        for (std::size_t i = 1; i < 4 && result.evaluations < budget; ++i) {
          for (std::size_t k = 0; k < 3; ++k) {
            simplex[i].second[k] =
                simplex[0].second[k] + 0.5 * (simplex[i].second[k] - simplex[0].second[k]);
          }
          simplex[i].first = refine(to_gains(simplex[i].second));
        }
      }
    }
  }
  return result;
}

void CostWeights::Validate() const {
  SettingsCheck("cost weight")
      .NonNegative(rn_error, "rn_error")
      .NonNegative(overshoot, "overshoot")
      .NonNegative(prot_over, "prot_over")
      .NonNegative(stall, "stall")
      .NonNegative(rate_lost, "rate_lost")
      .NonNegative(oscillation, "oscillation")
      .NonNegative(settled_error, "settled_error")
      .NonNegative(judge_from_s, "judge_from_s")
      .NonNegative(min_settling_s, "min_settling_s");
}

void TuneSettings::Validate() const {
  const auto grid = [](const std::vector<double>& values) {
    return !values.empty() && std::all_of(values.begin(), values.end(),
                                          [](double v) { return std::isfinite(v) && v >= 0.0; });
  };
  SettingsCheck("tune")
      .That(threads >= 1, "threads", "at least 1 thread")
      .That(grid(kp_grid), "kp_grid", "one or more gains >= 0")
      .That(grid(ki_grid), "ki_grid", "one or more gains >= 0")
      .That(grid(kv_grid), "kv_grid", "one or more gains >= 0")
      .That(refine_evaluations >= 0, "refine_evaluations", "a count >= 0");
  weights.Validate();
}

}  // namespace drillkit::control

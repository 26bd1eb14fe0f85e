#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "control/loop.h"
#include "model/drill_model.h"
#include "sim/simulation.h"

namespace drillkit::control {

// The R/N loop's gains that tuning searches (psi per in/rev; ki per sample or per second as
// the scenario says; the scheduled kinds' gains at their reference plant gain).
struct Gains {
  double kp = 0.0;
  double ki = 0.0;
  double kv = 0.0;
};

// The controller settings with `kind` and the R/N gains put in.
sim::ControllerSettings WithGains(sim::ControllerSettings controller,
                                  sim::ControllerKind kind,
                                  const Gains& gains);

// Each term is divided by its tolerance, so 1 is "at the limit": a mean R/N error of
// 0.01 in/rev, an overshoot of 0.05 in/rev, 1 s of P_rot above its maximum at one interface,
// 1 s of stalled feed, 2 % of the penetration rate lost, a settled feed swing of 50 psi
// (squared, so that a sustained oscillation dominates), a settled R/N 0.02 in/rev off its
// preset (squared).
struct CostWeights {
  double rn_error = 1.0;
  double overshoot = 1.0;
  double prot_over = 1.0;
  double stall = 1.0;
  double rate_lost = 1.0;
  double oscillation = 1.0;
  double settled_error = 1.0;
  // The first seconds of a run are the collaring transient from no feed: not judged.
  double judge_from_s = 5.0;
  // A layer drilled in less time than this has no settled part, so its settled swing and
  // R/N are not judged (its rate, P_rot and stall are): a rock several times faster than its
  // model is drilled through in 1-3 s, before the feed actuator's delay and lag have passed.
  double min_settling_s = 5.0;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// How one scenario ran under one set of gains.
struct CaseCost {
  std::string scenario;
  double rn_error_in_per_rev = 0.0;       // mean |R/N - preset| where R/N is regulated
  double overshoot_in_per_rev = 0.0;      // largest R/N above the preset
  double prot_over_s = 0.0;               // longest time with P_rot above its maximum, per layer
  double rate_lost_fraction = 0.0;        // of the steady operating points' penetration rate
  double feed_ptp_psi = 0.0;              // largest settled feed swing of a layer
  double settled_error_in_per_rev = 0.0;  // largest settled |R/N - preset| where reachable
  // Longest stretch with the feed demand at its minimum while R/N is below the preset: the
  // drill stopped feeding although the rock wants more.
  double stall_s = 0.0;
  double cost = 0.0;
  double simulated_s = 0.0;  // how long the run drilled, plant time
  // The acceptance of docs/control.md: settled swing under 50 psi, settled R/N within
  // 0.02 in/rev where the rock allows it, P_rot above its maximum for no more than 1 s, no
  // stall over 1 s, and no more than 5 % of the rate the steady operating points allow lost.
  bool meets_targets = false;
};

// The steady operating point of every rock of a scenario's strata at every speed set-point
// its schedule gives: what its runs are judged against. They depend on the controller's kind
// and presets, not on the gains, so a search finds them once.
class SteadyPoints {
 public:
  SteadyPoints(const model::DrillModel& model, const sim::Scenario& scenario);
  const OperatingPoint& At(const std::string& rock_id, double rpm_setpoint) const;

 private:
  std::map<std::pair<std::string, double>, OperatingPoint> points_;
};

// A target a run missed: which ("settled feed swing") and by what ("73 psi (< 50)").
struct Miss {
  std::string target;
  std::string detail;
  std::string Text() const { return target + " " + detail; }
};

// The targets a run missed; empty when it meets them all.
std::vector<Miss> MissedTargets(const CaseCost& c);

// Scores a finished run of `scenario` against the steady operating points of its layers
// (found on the model the run's plant drilled).
CaseCost ScoreRun(const SteadyPoints& points,
                  const sim::Scenario& scenario,
                  const sim::SimulationResult& result,
                  const CostWeights& weights);

struct Evaluation {
  Gains gains;
  double cost = 0.0;  // the mean of the cases' costs
  std::vector<CaseCost> cases;
};

// One run to judge: a scenario drilled by a plant that may differ from the model its
// controller believes (a plant drawn around the model, control/ensemble.h).
struct TuneCase {
  sim::Scenario scenario;
  model::DrillModel plant;
  std::string description;  // how the plant differs from the model; empty when it does not
};

// The scenarios each on the model itself.
std::vector<TuneCase> CasesOnTheModel(const model::DrillModel& model,
                                      const std::vector<sim::Scenario>& scenarios);

// Runs every case with its controller's kind replaced by `kind` and its R/N gains by the
// gains asked for, on `threads` threads; the controller believes `model`. The result does not
// depend on the thread count.
class Evaluator {
 public:
  Evaluator(const model::DrillModel& model,
            std::vector<TuneCase> cases,
            sim::ControllerKind kind,
            const CostWeights& weights,
            int threads);
  Evaluation operator()(const Gains& gains) const;
  std::size_t size() const { return cases_.size(); }

 private:
  const model::DrillModel& model_;
  std::vector<TuneCase> cases_;       // with the kind put in
  std::vector<SteadyPoints> points_;  // per case, on its plant
  CostWeights weights_;
  int threads_;
};

// One evaluation of the scenarios on the model (an Evaluator used once).
Evaluation Evaluate(const model::DrillModel& model,
                    const std::vector<sim::Scenario>& scenarios,
                    sim::ControllerKind kind,
                    const Gains& gains,
                    const CostWeights& weights,
                    int threads);

struct TuneSettings {
  sim::ControllerKind kind = sim::ControllerKind::kScheduled;
  int threads = 2;
  CostWeights weights;
  // A coarse grid first, then Nelder-Mead in (ln kp, ln ki, kv / 50) from its best point.
  std::vector<double> kp_grid = {1000.0, 2000.0, 4000.0, 8000.0};
  std::vector<double> ki_grid = {125.0, 250.0, 500.0, 1000.0};
  std::vector<double> kv_grid = {0.0, 50.0, 200.0};
  int refine_evaluations = 40;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

struct TuneResult {
  Evaluation best;
  int evaluations = 0;
  long simulations = 0;
};

// `progress` is told of each evaluation as it finishes (may be empty). The cases' controller
// believes `model`.
TuneResult Tune(const model::DrillModel& model,
                std::vector<TuneCase> cases,
                const TuneSettings& settings,
                const std::function<void(const Evaluation&, int)>& progress);

}  // namespace drillkit::control

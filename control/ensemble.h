#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "control/tune.h"
#include "model/drill_model.h"
#include "sim/simulation.h"

namespace drillkit::control {

// A closed range [low, high] a draw is taken from, uniformly.
struct Range {
  double low = 0.0;
  double high = 0.0;
};

// The plants a re-fit from a short log can give, around a model (docs/control.md): each
// rock's K times a factor drawn log-uniformly, its x and y moved by a uniform shift, and the
// actuators' delays and time constants drawn within ranges. Which ranges the defaults hold
// and why is docs/control.md's "Robustness" section; the defaults are its ranges.
struct PerturbRanges {
  Range k_factor{0.3, 3.0};             // K multiplied by e^u, u uniform in [ln low, ln high]
  Range x_shift{-0.15, 0.15};           // added to x (eq. 5.2)
  Range y_shift{-0.15, 0.15};           // added to y
  Range feed_delay_s{0.1, 0.4};         // eq. 6.4's delay
  Range feed_tau_s{0.15, 0.6};          // eq. 6.4's time constant
  Range rotary_wn_factor{0.7, 1.3};     // eq. 6.2's natural frequency times this
  std::optional<Range> rotary_delay_s;  // eq. 6.2's delay; absent: the model's
  // The operator's constant speed set-point, drawn for each run; absent: each scenario's own
  // schedule.
  std::optional<Range> rpm;

  // Throws drillkit::InputError naming `source` and the first range out of its bounds.
  void Validate(const std::string& source) const;
};

// Reads a --perturb specification: comma-separated KEY=VALUE, each key once, any left out
// keeping its default. K=LOW:HIGH (factors), x=S and y=S (shifts of -S to +S) or x=LOW:HIGH,
// feed_delay_s=LOW:HIGH, feed_tau_s=LOW:HIGH, rotary_wn=F (a factor of 1 - F to 1 + F) or
// LOW:HIGH factors, rotary_delay_s=LOW:HIGH, rpm=LOW:HIGH. "default" alone is the defaults.
// Throws drillkit::InputError naming `source` ("--perturb") and the entry.
PerturbRanges ParsePerturbRanges(const std::string& spec, const std::string& source);

// The two disjoint sets an ensemble tune uses: plants to tune on and plants to report on.
enum class DrawSet : std::uint64_t { kTuning = 0, kReporting = 1 };

// `count` plants drawn around `model`, each with one of `scenarios` in turn (draw i takes
// scenario i mod size) and, with a speed range, its own speed set-point. Draw i of a set
// depends only on (seed, set, i), so the reporting set does not change with the size of the
// tuning set, and no plant is in both. Each case's scenario is named "SET-I: SCENARIO at N
// rev/min" and its description lists the plant's perturbation of the scenario's rocks.
std::vector<TuneCase> DrawEnsemble(const model::DrillModel& model,
                                   const std::vector<sim::Scenario>& scenarios,
                                   const PerturbRanges& ranges,
                                   std::uint64_t seed,
                                   DrawSet set,
                                   std::size_t count);

}  // namespace drillkit::control

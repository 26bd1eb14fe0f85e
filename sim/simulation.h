#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
#include "sim/controller.h"
#include "sim/operator_schedule.h"
#include "sim/plant.h"

namespace drillkit::sim {

// Everything a closed-loop run needs besides the model (`drillkit.scenario/1`).
struct Scenario {
  std::string name;
  std::string description;
  model::Strata strata{{{0.0, 1.0, "rock"}}};
  // The column the controller believes (neighbouring holes' logs, section 4.4) for the
  // scheduled kinds' rock at the bit and the feed-forward; the plant's own when absent.
  std::optional<model::Strata> known_strata;
  OperatorSchedule schedule{0.0};
  ControllerSettings controller;
  PlantSettings plant;
  double start_depth_ft = 0.0;
  double initial_feed_psi = 0.0;        // W at the start (the bit just collared)
  std::optional<double> stop_depth_ft;  // stop when the bit reaches it
  double stop_time_s = 3600.0;          // and in any case after this long

  // Throws drillkit::Error: the step must divide the controller period, the stop depth lie
  // below the start and inside the strata, and every setting be valid.
  void Validate() const;
};

// One controller-rate sample of a run, at the instant the controller reads the plant.
struct Sample {
  double time_s = 0.0;
  double depth_ft = 0.0;
  std::size_t layer = 0;
  double rpm_setpoint = 0.0;
  double rpm = 0.0;
  double feed_demand_psi = 0.0;
  double feed_psi = 0.0;
  double rot_psi = 0.0;
  double dist_psi = 0.0;
  double rate_ft_per_hr = 0.0;
  double rn_in_per_rev = 0.0;  // R / (5 N) of the plant (not the filtered measurement)
  Mode mode = Mode::kPenetrationPerRev;
  double gain_scale = 1.0;  // the R/N gains' multiplier in force (1 for the thesis kind)
  // With rock_source recognized: the believed rock (an index into the believed model's rocks
  // in id order, their count for the unknown rock) and its probability; -1 and NaN otherwise.
  int believed_rock = -1;
  double believed_probability = std::numeric_limits<double>::quiet_NaN();
};

// With rock_source recognized: where the believed rock changed.
struct RockChange {
  double time_s = 0.0;
  double depth_ft = 0.0;
  std::string rock;  // a rock id of the believed model, or "unknown"
  double probability = 0.0;
};

struct ModeSwitch {
  double time_s = 0.0;
  double depth_ft = 0.0;
  Mode to = Mode::kPenetrationPerRev;
};

struct SimulationResult {
  std::vector<Sample> samples;
  std::vector<ModeSwitch> switches;
  std::vector<RockChange> rock_changes;  // with rock_source recognized, the first one at the start
  bool reached_stop_depth = false;
  double end_time_s = 0.0;
  double end_depth_ft = 0.0;
};

// Runs the plant at its step with the controller at its period (zero-order hold between
// samples) and the operator's schedule, from the start depth until the stop depth or time.
// `record` false keeps only the switches and the end (for tuning sweeps).
SimulationResult Simulate(const model::DrillModel& model,
                          const Scenario& scenario,
                          bool record = true);

// The same on a plant that is not what the controller believes: the plant runs
// `plant_model`'s laws and actuators, while the scheduled kinds' exponents and the
// feed-forward's laws come from `believed_model` (a plant drawn around its model,
// control/ensemble.h). Both must hold every rock of the strata.
SimulationResult Simulate(const model::DrillModel& plant_model,
                          const model::DrillModel& believed_model,
                          const Scenario& scenario,
                          bool record = true);

}  // namespace drillkit::sim

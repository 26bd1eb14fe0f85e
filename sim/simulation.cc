#include "sim/simulation.h"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "core/limits.h"
#include "sim/feed_forward.h"
#include "sim/online_recognition.h"

namespace drillkit::sim {
namespace {

// The simulator's guard on its own state: a law that overflows (a coefficient at the edge of
// its range, an exponent on a huge feed) stops the run, naming the time and the quantity.
void RequireFinite(const PlantState& state) {
  const std::pair<const char*, double> quantities[] = {
      {"depth_ft", state.depth_ft},
      {"rate_ft_per_hr", state.rate_ft_per_hr},
      {"feed_psi", state.feed_psi},
      {"rot_psi", state.rot_psi},
      {"dist_psi", state.dist_psi},
      {"speed_rpm", state.speed_rpm},
      {"measured rate_ft_per_hr", state.measured_rate_ft_per_hr}};
  for (const auto& [name, value] : quantities) {
    if (!std::isfinite(value)) {
      std::ostringstream place;
      place << "t = " << state.time_s << " s";
      throw InputError("the simulation", place.str(),
                       std::string("expected a finite ") + name + ", got " + std::to_string(value) +
                           " (the model's laws overflow here)");
    }
  }
}

}  // namespace

void Scenario::Validate() const {
  plant.Validate();
  controller.Validate();
  const double ratio = controller.period_s / plant.step_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1.0) {
    throw Error("the plant step " + std::to_string(plant.step_s) +
                " s does not divide the controller period " + std::to_string(controller.period_s) +
                " s");
  }
  if (!std::isfinite(start_depth_ft)) throw Error("start_depth_ft must be finite");
  if (stop_depth_ft) {
    if (!(*stop_depth_ft > start_depth_ft)) {
      throw Error("the stop depth must lie below the start depth");
    }
    if (*stop_depth_ft > strata.bottom_ft()) {
      throw Error("the stop depth lies below the bottom of the strata");
    }
  }
  if (start_depth_ft < strata.top_ft() || start_depth_ft >= strata.bottom_ft()) {
    throw Error("the start depth lies outside the strata");
  }
  if (!(stop_time_s > 0.0) || !(stop_time_s <= kMaxRunSeconds)) {
    throw Error("the stop time must be positive and at most " + std::to_string(kMaxRunSeconds) +
                " s (drillkit's limit on one run)");
  }
  if (!(stop_time_s / plant.step_s <= kMaxPlantStepsPerRun)) {
    throw Error("the run needs " + std::to_string(stop_time_s / plant.step_s) +
                " plant steps (stop time / plant step), above drillkit's limit of 1e9 per run");
  }
  if (!(initial_feed_psi >= 0.0) || !std::isfinite(initial_feed_psi)) {
    throw Error("initial_feed_psi must be >= 0");
  }
}

SimulationResult Simulate(const model::DrillModel& model, const Scenario& scenario, bool record) {
  return Simulate(model, model, scenario, record);
}

SimulationResult Simulate(const model::DrillModel& plant_model,
                          const model::DrillModel& believed_model,
                          const Scenario& scenario,
                          bool record) {
  scenario.Validate();
  const Plant plant(plant_model, scenario.strata, scenario.plant);
  const Controller controller(scenario.controller);
  const ControllerSettings& settings = scenario.controller;
  std::optional<FeedForward> feed_forward;
  const model::Strata& believed = scenario.known_strata ? *scenario.known_strata : scenario.strata;
  if (settings.feed_forward.enabled) feed_forward.emplace(believed_model, believed, settings);
  // What the scheduled kinds know of the rock at the bit: eq. 5.2's x and table 5.4's b.
  std::vector<std::pair<double, double>> layer_exponents;
  for (const model::Layer& layer : believed.layers()) {
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    if (!settings.schedule.rock_known || layer.rock_id == model::kUnknownRockId) {
      layer_exponents.emplace_back(kUnknown, kUnknown);
      continue;
    }
    layer_exponents.emplace_back(believed_model.RockById(layer.rock_id).penetration_rate.x,
                                 believed_model.DisturbanceLaw(layer.rock_id).b);
  }
  std::optional<OnlineRecognizer> recognizer;
  if (settings.rock_source == RockSource::kRecognized) {
    recognizer.emplace(believed_model, settings.recognition);
  }
  const long steps_per_period = std::lround(scenario.controller.period_s / scenario.plant.step_s);
  const long max_periods =
      static_cast<long>(std::ceil(scenario.stop_time_s / scenario.controller.period_s));

  double rpm_setpoint = scenario.schedule.RpmAt(0.0, scenario.start_depth_ft);
  PlantState state =
      plant.Initial(scenario.start_depth_ft, rpm_setpoint, scenario.initial_feed_psi);
  const Measurement first = plant.Measure(state);
  ControllerState control =
      controller.Initial(scenario.initial_feed_psi, {first.rn_in_per_rev, first.rot_psi});
  double deepest_ft = state.depth_ft;

  SimulationResult result;
  if (record) result.samples.reserve(static_cast<std::size_t>(max_periods) + 1);
  for (long period = 0; period <= max_periods; ++period) {
    // Sample instant: read, decide, and hold the output for the period.
    const double time_s = static_cast<double>(period) * scenario.controller.period_s;
    rpm_setpoint = scenario.schedule.RpmAt(time_s, deepest_ft);
    const Measurement m = plant.Measure(state);
    auto [x, b] = layer_exponents[believed.LayerIndexAt(state.depth_ft)];
    if (recognizer) {
      recognizer->Update(state.depth_ft, state.feed_psi, m.speed_rpm, m.rate_ft_per_hr,
                         state.measured_dist_psi);
      const std::size_t rock = recognizer->believed();
      const std::string& id = recognizer->states()[rock];
      if (result.rock_changes.empty() || result.rock_changes.back().rock != id) {
        result.rock_changes.push_back({time_s, state.depth_ft, id, recognizer->probability()});
      }
      constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
      const bool known = !recognizer->IsUnknown(rock) && settings.schedule.rock_known;
      x = known ? believed_model.RockById(id).penetration_rate.x : kUnknown;
      b = known && believed_model.RockById(id).disturbance_pressure
              ? believed_model.RockById(id).disturbance_pressure->b
              : kUnknown;
    }
    ControllerInputs inputs{m.rn_in_per_rev, m.rot_psi, state.feed_psi, x, b};
    inputs.dist_psi = state.measured_dist_psi;
    if (feed_forward) {
      inputs.feed_cap_psi = feed_forward->CapPsi(state.depth_ft, m.rate_ft_per_hr, m.speed_rpm);
    }
    const double demand = controller.Update(control, inputs);
    if (control.switched) result.switches.push_back({time_s, state.depth_ft, control.mode});
    if (record) {
      Sample sample;
      sample.time_s = time_s;
      sample.depth_ft = state.depth_ft;
      sample.layer = state.layer;
      sample.rpm_setpoint = rpm_setpoint;
      sample.rpm = state.speed_rpm;
      sample.feed_demand_psi = control.demand_psi;
      sample.feed_psi = state.feed_psi;
      sample.rot_psi = state.rot_psi;
      sample.dist_psi = state.dist_psi;
      sample.rate_ft_per_hr = state.rate_ft_per_hr;
      sample.rn_in_per_rev =
          state.rate_ft_per_hr / (5.0 * std::max(state.speed_rpm, scenario.plant.min_speed_rpm));
      sample.mode = control.mode;
      sample.gain_scale = control.gain.scale;
      if (recognizer) {
        sample.believed_rock = static_cast<int>(recognizer->believed());
        sample.believed_probability = recognizer->probability();
      }
      result.samples.push_back(sample);
    }
    const bool done = (scenario.stop_depth_ft && state.depth_ft >= *scenario.stop_depth_ft) ||
                      period == max_periods;
    if (done) break;
    const PlantInputs held{rpm_setpoint, demand};
    for (long k = 0; k < steps_per_period; ++k) plant.Advance(state, held);
    RequireFinite(state);
    deepest_ft = std::max(deepest_ft, state.depth_ft);
  }
  result.reached_stop_depth =
      scenario.stop_depth_ft.has_value() && state.depth_ft >= *scenario.stop_depth_ft;
  result.end_time_s = state.time_s;
  result.end_depth_ft = state.depth_ft;
  return result;
}

}  // namespace drillkit::sim

#include "sim/plant.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace drillkit::sim {
namespace {

constexpr double kSecondsPerHour = 3600.0;
constexpr double kInchesPerFootPerMinutesPerHour = 12.0 / 60.0;  // R/N = R / (5 N)

void Require(bool ok, const char* field, const char* expected) {
  if (!ok) throw Error(std::string("plant setting ") + field + ": expected " + expected);
}

}  // namespace

void PlantSettings::Validate() const {
  Require(step_s > 0.0 && std::isfinite(step_s), "step_s", "a positive step");
  Require(min_feed_psi > 0.0 && std::isfinite(min_feed_psi), "min_feed_psi", "a positive value");
  Require(min_speed_rpm > 0.0 && std::isfinite(min_speed_rpm), "min_speed_rpm", "a positive value");
  Require(measurement_lag_s > 0.0 && std::isfinite(measurement_lag_s), "measurement_lag_s",
          "a positive time constant");
  Require(inertia_psi_per_rpm_per_s >= 0.0 && std::isfinite(inertia_psi_per_rpm_per_s),
          "inertia_psi_per_rpm_per_s", "a value >= 0");
  Require(rate_noise_ft_per_hr >= 0.0 && std::isfinite(rate_noise_ft_per_hr),
          "rate_noise_ft_per_hr", "a value >= 0");
  Require(dist_noise_psi >= 0.0 && std::isfinite(dist_noise_psi), "dist_noise_psi", "a value >= 0");
}

Plant::Plant(const model::DrillModel& model,
             const model::Strata& strata,
             const PlantSettings& settings)
    : model_(model),
      strata_(strata),
      settings_((settings.Validate(), settings)),
      rotary_(filters::SecondOrderLowPass(model.rotary_actuator.wn_rad_per_s,
                                          model.rotary_actuator.zeta,
                                          model.rotary_actuator.gain),
              model.rotary_actuator.delay_s,
              settings.delay,
              settings.step_s),
      feed_(filters::FirstOrderLowPass(model.feed_actuator.tau_s, model.feed_actuator.gain),
            model.feed_actuator.delay_s,
            settings.delay,
            settings.step_s),
      measurement_blend_(1.0 - std::exp(-settings.step_s / settings.measurement_lag_s)),
      depth_per_rate_sum_(0.5 * settings.step_s / kSecondsPerHour) {
  for (const model::Layer& layer : strata_.layers()) {
    const auto it = model_.rocks.find(layer.rock_id);
    if (it == model_.rocks.end()) {
      throw Error("the strata name rock \"" + layer.rock_id + "\" (" +
                  std::to_string(layer.top_ft) + " ft) that the model does not have");
    }
    const model::Rock& rock = it->second;
    const model::DisturbancePressureLaw& dist = model_.DisturbanceLaw(layer.rock_id);
    layer_laws_.push_back({std::log(rock.penetration_rate.K), rock.penetration_rate.x,
                           rock.penetration_rate.y, std::log(dist.a), dist.b});
    layer_bottoms_ft_.push_back(layer.bottom_ft);
  }
  // The last layer extends without end: below the column the bit stays in its rock.
  layer_bottoms_ft_.back() = std::numeric_limits<double>::infinity();
}

void Plant::UpdateLayer(PlantState& state) const {
  while (state.layer + 1 < layer_bottoms_ft_.size() &&
         state.depth_ft >= layer_bottoms_ft_[state.layer]) {
    ++state.layer;
  }
}

void Plant::UpdateAlgebraic(PlantState& state, bool bit_on_rock) const {
  const RockLaw& law = layer_laws_[state.layer];
  const model::RotationFriction& friction = model_.rotation_friction;
  const double droop = model_.rotary_droop.rpm_per_psi;
  const double no_load_rpm = rotary_.Output(state.rotary);
  state.feed_psi = feed_.Output(state.feed);

  const double ln_w = std::log(std::max(state.feed_psi, settings_.min_feed_psi));
  state.bit_on_rock = bit_on_rock;
  state.dist_psi = bit_on_rock ? std::exp(law.ln_a + law.b * ln_w) : 0.0;  // table 5.4
  const double inertia_psi =
      settings_.inertia_psi_per_rpm_per_s == 0.0
          ? 0.0
          : settings_.inertia_psi_per_rpm_per_s * rotary_.OutputRate(state.rotary);
  // eqs. 4.15 and 6.3 solved together.
  const double load_psi = friction.offset_psi + state.dist_psi + inertia_psi;
  state.speed_rpm = (no_load_rpm - droop * load_psi) / (1.0 + droop * friction.per_rpm_psi);
  state.rot_psi = load_psi + friction.per_rpm_psi * state.speed_rpm;
  if (state.rot_psi > model_.rig.relief_valve_psi) {
    state.rot_psi = model_.rig.relief_valve_psi;
    state.speed_rpm = no_load_rpm - droop * state.rot_psi;
  }
  state.speed_rpm = std::max(state.speed_rpm, 0.0);
  const double ln_n = std::log(std::max(state.speed_rpm, settings_.min_speed_rpm));
  state.rate_ft_per_hr =
      bit_on_rock ? std::exp(law.ln_k + law.x * ln_w + law.y * ln_n) : 0.0;  // eq. 5.2
}

PlantState Plant::Initial(double depth_ft, double rpm_ref, double feed_psi) const {
  PlantState state;
  state.time_s = 0.0;
  state.depth_ft = depth_ft;
  state.layer = strata_.LayerIndexAt(depth_ft);
  const double rpm_input = std::clamp(rpm_ref, 0.0, model_.rig.rotary_speed_limit_rpm);
  state.rotary = rotary_.SteadyState(rpm_input);
  state.feed = feed_.SteadyState(std::clamp(feed_psi, 0.0, model_.rig.max_feed_psi));
  state.noise.seed(settings_.noise_seed);
  UpdateAlgebraic(state, true);
  state.measured_rate_ft_per_hr = state.rate_ft_per_hr;
  state.measured_dist_psi = state.dist_psi;
  return state;
}

void Plant::Advance(PlantState& state, const PlantInputs& inputs) const {
  const double h = settings_.step_s;
  const double rpm_input = std::clamp(inputs.rpm_ref, 0.0, model_.rig.rotary_speed_limit_rpm);
  const double feed_input = std::clamp(inputs.feed_ref_psi, 0.0, model_.rig.max_feed_psi);
  const double rate_before = state.rate_ft_per_hr;

  rotary_.Advance(state.rotary, rpm_input);
  feed_.Advance(state.feed, feed_input);
  state.time_s += h;
  UpdateAlgebraic(state, inputs.bit_on_rock);
  state.depth_ft += (rate_before + state.rate_ft_per_hr) * depth_per_rate_sum_;
  const std::size_t layer_before = state.layer;
  UpdateLayer(state);
  if (state.layer != layer_before) UpdateAlgebraic(state, inputs.bit_on_rock);

  double rate_seen = state.rate_ft_per_hr;
  double dist_seen = state.dist_psi;
  if (settings_.rate_noise_ft_per_hr > 0.0 || settings_.dist_noise_psi > 0.0) {
    std::normal_distribution<double> unit(0.0, 1.0);
    rate_seen += settings_.rate_noise_ft_per_hr * unit(state.noise);
    dist_seen += settings_.dist_noise_psi * unit(state.noise);
  }
  state.measured_rate_ft_per_hr += measurement_blend_ * (rate_seen - state.measured_rate_ft_per_hr);
  state.measured_dist_psi += measurement_blend_ * (dist_seen - state.measured_dist_psi);
}

Measurement Plant::Measure(const PlantState& state) const {
  Measurement m;
  m.speed_rpm = state.speed_rpm;
  m.rate_ft_per_hr = state.measured_rate_ft_per_hr;
  m.rot_psi = std::min(model_.rotation_friction.RotPsi(state.speed_rpm) + state.measured_dist_psi,
                       model_.rig.relief_valve_psi);
  // R/N [in/rev] = R [ft/hr] 12 / (60 N [rev/min]) = R / (5 N); guarded as N -> 0.
  m.rn_in_per_rev = m.rate_ft_per_hr * kInchesPerFootPerMinutesPerHour /
                    std::max(state.speed_rpm, settings_.min_speed_rpm);
  return m;
}

}  // namespace drillkit::sim

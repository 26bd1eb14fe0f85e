#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
#include "sim/actuator.h"

namespace drillkit::sim {

// Settings of the simulated plant (fig. 7.5) that the model file does not hold.
struct PlantSettings {
  double step_s = 0.001;  // integration step, > 0
  DelayMethod delay = DelayMethod::kExact;
  // Section 8.1: W and N never reach zero in the bit-rock laws, so R does not vanish at
  // the start and end of a run. Both > 0.
  double min_feed_psi = 1.0;
  double min_speed_rpm = 1.0;
  // Section 7.6: R and P_dist pass first-order filters before the controller, > 0.
  double measurement_lag_s = 0.1;
  // J_l/K_p of eq. 4.15, psi per (rev/min per s), >= 0; 0 leaves the inertia term out.
  double inertia_psi_per_rpm_per_s = 0.0;
  // Gaussian measurement noise on R and P_dist before their filters (standard deviations),
  // >= 0, drawn from a std::mt19937_64 seeded with `noise_seed`.
  double rate_noise_ft_per_hr = 0.0;
  double dist_noise_psi = 0.0;
  std::uint64_t noise_seed = 1;

  // Throws drillkit::Error naming the first invalid field.
  void Validate() const;
};

// What the operator and the controller send to the plant, held over a step.
struct PlantInputs {
  double rpm_ref = 0.0;       // rotary speed set-point N_ref, rev/min
  double feed_ref_psi = 0.0;  // feed pressure demand W_ref, psi
  // False with the bit off bottom (turning in air, or a rod change): no P_dist, no
  // penetration, and the feed actuator works against no rock.
  bool bit_on_rock = true;
};

// The plant's complete state between two steps. Copyable; a Plant never changes.
struct PlantState {
  double time_s = 0.0;
  double depth_ft = 0.0;
  std::size_t layer = 0;  // index into the strata of the rock at depth_ft
  Actuator::State rotary;
  Actuator::State feed;
  // Algebraic outputs at time_s.
  double speed_rpm = 0.0;       // N after droop (eq. 6.3)
  double feed_psi = 0.0;        // W
  double rot_psi = 0.0;         // P_rot (eq. 4.15), capped by the relief valve
  double dist_psi = 0.0;        // P_dist = a W^b
  double rate_ft_per_hr = 0.0;  // R = K W^x N^y
  // The 0.1 s filtered measurements the controller sees (section 7.6).
  double measured_rate_ft_per_hr = 0.0;
  double measured_dist_psi = 0.0;
  bool bit_on_rock = true;
  std::mt19937_64 noise;
};

// What the controller reads from the plant at a sample instant.
struct Measurement {
  double speed_rpm = 0.0;
  double rate_ft_per_hr = 0.0;  // filtered R
  double rot_psi = 0.0;         // friction line at N plus filtered P_dist, capped
  double rn_in_per_rev = 0.0;   // filtered R / (5 N), N guarded by min_speed_rpm
};

// The drilling plant of fig. 7.5 driven by a DrillModel along a strata column:
//  - rotary actuator N_ref -> saturation [0, rig limit] -> eq. 6.2 -> N_no_load;
//  - feed actuator W_ref -> saturation [0, rig max feed] -> eq. 6.4 -> W;
//  - bit-rock interface of the rock at the current depth: R = K W^x N^y (eq. 5.2),
//    P_dist = a W^b (table 5.4), with W, N floored at the section 8.1 minimums;
//  - P_rot = offset + per_rpm N + P_dist + J/Kp dN/dt (eqs. 4.15, 5.9) and the droop
//    N = N_no_load - k P_rot (eq. 6.3), solved together in closed form
//    N = (N_no_load - k (offset + P_dist + J/Kp dN/dt)) / (1 + k per_rpm), with P_rot capped
//    at the relief valve (then N = N_no_load - k P_relief);
//  - depth' = R / 3600 ft/s, integrated with the trapezoidal rule;
//  - measurements of R and P_dist through first-order lags, sampled exactly.
// The actuators are linear, so they are advanced by their exact zero-order-hold
// discretisation: their only error is holding the input over a step, and the controller's
// output is held for a whole period anyway.
class Plant {
 public:
  // Throws drillkit::Error when a rock of the strata is not in the model or a setting is
  // invalid.
  Plant(const model::DrillModel& model, const model::Strata& strata, const PlantSettings& settings);

  // At rest at `depth_ft`: the rotary turning steadily at `rpm_ref` (saturated), the feed at
  // `feed_psi`, the filters settled.
  PlantState Initial(double depth_ft, double rpm_ref, double feed_psi) const;
  // Advances one step of settings().step_s with `inputs` held.
  void Advance(PlantState& state, const PlantInputs& inputs) const;
  Measurement Measure(const PlantState& state) const;

  const PlantSettings& settings() const { return settings_; }
  const model::Strata& strata() const { return strata_; }
  const model::DrillModel& model() const { return model_; }

 private:
  // A rock's laws in log form, so one step costs two logarithms and two exponentials.
  struct RockLaw {
    double ln_k;
    double x;
    double y;
    double ln_a;
    double b;
  };

  void UpdateAlgebraic(PlantState& state, bool bit_on_rock) const;
  void UpdateLayer(PlantState& state) const;

  model::DrillModel model_;
  model::Strata strata_;
  PlantSettings settings_;
  Actuator rotary_;
  Actuator feed_;
  std::vector<RockLaw> layer_laws_;
  std::vector<double> layer_bottoms_ft_;  // the last is +infinity
  double measurement_blend_;              // 1 - e^(-h / lag)
  double depth_per_rate_sum_;             // h / 2 / 3600: trapezoid of R in ft/hr to ft
};

}  // namespace drillkit::sim

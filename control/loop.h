#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>

#include "model/drill_model.h"
#include "sim/controller.h"
#include "sim/plant.h"

namespace drillkit::control {

// Where the two-mode controller holds the plant once the transient is over.
enum class OperatingMode {
  kPenetrationPerRev,  // R/N at its preset
  kRotationPressure,   // the preset R/N needs P_rot above its maximum: P_rot at its preset
  kFeedSaturated,      // no feed within the limits reaches either preset: the loop is open
  // The scheduled kinds' P_rot override caps the R/N loop where the preset R/N needs P_rot
  // above its preset: P_rot held at its preset without a switch.
  kRotOverride,
};
const char* OperatingModeName(OperatingMode mode);  // "rn", "prot", "saturated", "override"

// The steady state of one rock at one rotary speed set-point, and the closed loop's plant
// linearised there: a small change dW of the demand (after the feed actuator) moves the
// loop's measured output by lagged_per_psi dW through the 0.1 s measurement lag of
// section 7.6 and by direct_per_psi dW at once (through the droop of N, eq. 6.3).
struct OperatingPoint {
  std::string rock_id;
  double rpm_setpoint = 0.0;
  OperatingMode mode = OperatingMode::kPenetrationPerRev;
  double feed_demand_psi = 0.0;
  double feed_psi = 0.0;
  double speed_rpm = 0.0;
  double rate_ft_per_hr = 0.0;
  double rn_in_per_rev = 0.0;
  double rot_psi = 0.0;
  double lagged_per_psi = 0.0;
  double direct_per_psi = 0.0;
  // The R/N gains' multiplier the scheduled and adaptive kinds hold here (1 for the thesis
  // kind and in P_rot regulation): reference / (x (R/N) / W), bounded.
  double gain_scale = 1.0;
  // kRotOverride: the override's estimate b P_rot / W of dP_rot/dW, psi per psi.
  double override_slope = 0.0;
};

// Solves the steady plant (sim::Plant at rest) for the feed that holds the active preset.
// Throws drillkit::Error when the model has no such rock.
OperatingPoint FindOperatingPoint(const model::DrillModel& model,
                                  const std::string& rock_id,
                                  double rpm_setpoint,
                                  const sim::ControllerSettings& controller,
                                  const sim::PlantSettings& plant);

struct Margins {
  bool open_loop = false;  // kFeedSaturated: no feedback, no margins
  bool stable = false;     // every closed-loop pole inside the unit circle
  double spectral_radius = 0.0;
  // 20 log10 of the factor the loop gain may grow by before instability; negative when the
  // loop is unstable. +infinity when the phase never reaches -180 degrees.
  double gain_margin_db = 0.0;
  double phase_crossover_hz = 0.0;
  // 180 degrees plus the loop's phase where its gain is 1 (the smallest over crossings);
  // negative when unstable. +infinity when the gain never reaches 1.
  double phase_margin_deg = 0.0;
  double gain_crossover_hz = 0.0;
  double delay_margin_s = 0.0;  // extra delay the loop tolerates: phase margin / crossover
};

// The loop of fig. 7.3 closed around the linearised plant, sampled as the controller sees it:
// the feed actuator W/W_ref = gain e^(-delay s) / (tau s + 1) (eq. 6.4) behind a zero-order
// hold, the measurement lag, the 10 Hz controller (error filter, PI with Ki per sample or per
// second, the minor loop in either reading, the gain multiplier) and its computation delay.
// The delay is sampled exactly (modified z-transform), fractional parts included.
class LinearLoop {
 public:
  LinearLoop(const model::DrillModel& model,
             const OperatingPoint& point,
             const sim::ControllerSettings& controller,
             const sim::PlantSettings& plant);

  // The loop gain L(e^(j w T)) broken at the demand: the closed loop's poles are the zeros
  // of 1 + L.
  std::complex<double> Response(double frequency_hz) const;
  // The closed loop's state transition matrix over one controller period.
  Eigen::MatrixXd ClosedLoop() const;
  Margins ComputeMargins() const;

 private:
  std::complex<double> Controller(std::complex<double> z) const;
  // y(z) / u(z), or with `feed` the actuator's output W(z) / u(z).
  std::complex<double> Plant(std::complex<double> z, bool feed = false) const;

  bool open_loop_ = false;
  double period_s_ = 0.0;
  // Plant: x[k+1] = phi x[k] + gamma_now u[k - m] + gamma_before u[k - m - 1], y = c x.
  Eigen::Matrix2d phi_;
  Eigen::Vector2d gamma_now_;
  Eigen::Vector2d gamma_before_;
  Eigen::RowVector2d c_;
  int delay_samples_ = 0;  // m
  // Controller, in the deviation y of the loop's output.
  double scale_ = 1.0;
  double kp_ = 0.0;
  double ki_ = 0.0;  // per sample
  double error_keep_ = 0.0;
  bool derivative_ = true;
  double minor_keep_ = 0.0;   // derivative: Tn / (Tn + T); lag: e^(-T / Tn)
  double minor_input_ = 0.0;  // derivative: kv / (Tn + T); lag: (1 - e^(-T / Tn)) kv
  int computation_delay_ = 0;
  // kRotOverride: the demand is W + (preset - P_rot) / slope, W the actuator's state.
  bool override_ = false;
  double override_gain_ = 0.0;  // 1 / slope
};

// The margins of each rock at each speed set-point, rocks outer (what `drillkit margins`
// tabulates). Throws drillkit::Error when the model lacks a rock.
struct MarginsCase {
  OperatingPoint point;
  Margins margins;
};
std::vector<MarginsCase> MarginsGrid(const model::DrillModel& model,
                                     const std::vector<std::string>& rock_ids,
                                     const std::vector<double>& speeds_rpm,
                                     const sim::ControllerSettings& controller,
                                     const sim::PlantSettings& plant);

}  // namespace drillkit::control

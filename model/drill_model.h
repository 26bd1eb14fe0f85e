#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace drillkit::model {

// How well a law fits the observations it was fitted on (tables 5.1, 5.3, 5.4). Every
// statistic is optional: a hand-entered law has none.
struct FitStats {
  std::optional<double> r2;                  // eq. 5.5, in [-inf, 1]
  std::optional<int> observations;           // observations used in the fit, >= 0
  std::optional<double> discarded_fraction;  // outliers not used, in [0, 1]
  // Power laws fitted in logs: the standard deviation of the ln residuals of the observations
  // used, sqrt(RSS / (n - p)), >= 0. Rock recognition scores an interval with it.
  std::optional<double> residual_sd_ln;
};

// Penetration rate R = K W^x N^y (eq. 5.2, table 5.1), R in ft/hr, W feed pressure in psi,
// N rotary speed in rev/min. K > 0.
struct PenetrationRateLaw {
  double K = 0.0;
  double x = 0.0;
  double y = 0.0;
  FitStats fit;

  double RateFtPerHr(double feed_psi, double speed_rpm) const;
};

// Disturbance pressure P_dist = a W^b (table 5.4), P_dist and W in psi. a > 0.
struct DisturbancePressureLaw {
  double a = 0.0;
  double b = 0.0;
  FitStats fit;

  double DistPsi(double feed_psi) const;
};

// Warren's torque model in pressures, P_dist = [K1 + K2 sqrt(R/N)] W (eq. 5.7, table 5.3),
// R/N in in/rev.
struct WarrenTorqueLaw {
  double K1 = 0.0;
  double K2 = 0.0;
  FitStats fit;

  double DistPsi(double feed_psi, double rn_in_per_rev) const;
};

// The laws of one rock type, fitted with one bit. A rock whose disturbance pressure could
// not be fitted (a log without a rotation load, or without a friction line to take from it)
// holds its penetration-rate law alone: written and read back as `rate_only`, and refused by
// name by whatever needs P_dist (DrillModel::DisturbanceLaw).
struct Rock {
  std::string display_name;
  PenetrationRateLaw penetration_rate;
  std::optional<DisturbancePressureLaw> disturbance_pressure;
  std::optional<WarrenTorqueLaw> warren;
};

// Rotation pressure of the bit turning in air, P_rot = offset + per_rpm N (eqs. 4.18, 5.9):
// the Coulomb and viscous friction of the rotary head, T_cb/K_p and B/K_p.
struct RotationFriction {
  double offset_psi = 0.0;
  double per_rpm_psi = 0.0;
  FitStats fit;

  double RotPsi(double speed_rpm) const { return offset_psi + per_rpm_psi * speed_rpm; }
};

// Speed lost to load, N = N_no_load - rpm_per_psi P_rot (eq. 6.3). rpm_per_psi >= 0.
struct RotaryDroop {
  double rpm_per_psi = 0.0;
};

// Rotary actuator N(s)/N_ref(s) = gain wn^2 e^(-delay s) / (s^2 + 2 zeta wn s + wn^2)
// (eq. 6.2). wn > 0 in rad/s, zeta in (0, 5], delay >= 0 in s, gain > 0.
struct RotaryActuator {
  double wn_rad_per_s = 0.0;
  double zeta = 0.0;
  double delay_s = 0.0;
  double gain = 1.0;
};

// Feed actuator W(s)/W_ref(s) = gain e^(-delay s) / (tau s + 1) (eq. 6.4). tau > 0 in s,
// delay >= 0 in s, gain > 0.
struct FeedActuator {
  double tau_s = 0.0;
  double delay_s = 0.0;
  double gain = 1.0;
};

// How the rig's hydraulic pressures become the forces of a weight-on-bit model: the weight on
// bit is proportional to the feed pressure W (eqs 4.6-4.9, W already less the retention
// pressure of eq 4.5), W_bit = feed_area_in2 W, and the rotary motors' torque to the rotation
// pressure, T = K_p P_rot (eq 4.12). For an electric top drive K_p defines the rotation
// pressure the controller's psi limits are read in.
struct Hydraulics {
  double feed_area_in2 = 0.0;          // beta of eq 4.9 in lbf/psi: the feed cylinders' piston
                                       // area A_a together, times the chain's force ratio; > 0
  double torque_ft_lbf_per_psi = 0.0;  // K_p of eq 4.12, > 0

  double WobKlbf(double feed_psi) const { return feed_area_in2 * feed_psi / 1000.0; }
};

// Facts of the rig and bit the model belongs to (sections 4.2, 4.5, 5.1, 5.4).
struct Rig {
  double bit_diameter_in = 0.0;          // 12.25 in for the Smith Q2J of the field tests
  double longest_insert_in = 0.0;        // R/N above this buries the inserts (section 5.4)
  double rod_length_ft = 0.0;            // one steel rod, 35 ft on the D75K
  double rotary_speed_limit_rpm = 0.0;   // the rotary motors reach 120-125 rev/min (4.5)
  double max_feed_psi = 0.0;             // largest feed pressure the feed actuator delivers
  double relief_valve_psi = 0.0;         // the rotation circuit's relief valve opens here (5.1)
  std::optional<Hydraulics> hydraulics;  // needed to run a weight-on-bit model
};

// Where a model came from.
struct Provenance {
  std::string source;            // what it was fitted from, or where it was transcribed from
  std::string created;           // ISO 8601 date or time
  std::string drillkit_version;  // version of the drillkit that wrote it
  std::vector<std::string> inputs;
  std::string notes;
};

// What W is in the laws: the thesis's rig logs feed pressure (psi); rigs with a load cell
// log weight on bit (klbf). The rotation side (the friction line, P_dist) is in psi of
// rotation pressure in both: a torque log is read through the rig's K_p. The simulator drives
// the feed actuator in psi, so it runs a weight-on-bit model through the rig's hydraulics
// (InFeedPressure).
enum class WQuantity { kFeedPressure, kWeightOnBit };

// The identified drill and rock: everything the simulator needs to run the plant.
struct DrillModel {
  WQuantity w_quantity = WQuantity::kFeedPressure;
  std::map<std::string, Rock> rocks;  // by rock id, e.g. "sandy_shale"
  RotationFriction rotation_friction;
  RotaryDroop rotary_droop;
  RotaryActuator rotary_actuator;
  FeedActuator feed_actuator;
  Rig rig;
  Provenance provenance;

  // The rock with this id; throws drillkit::Error when the model has none.
  const Rock& RockById(const std::string& rock_id) const;
  // Its disturbance-pressure law; throws drillkit::Error naming the rock when the model
  // holds its penetration-rate law alone.
  const DisturbancePressureLaw& DisturbanceLaw(const std::string& rock_id) const;
};

// The model with its laws in feed pressure, for `task` (the simulator, the synth, the
// margins), which drive the feed actuator in psi. A weight-on-bit model's laws are rewritten
// through rig.hydraulics exactly, W_bit = beta W (eq 4.9): K beta^x, a beta^b, K1 beta and
// K2 beta. Throws drillkit::InputError naming `file` when a weight-on-bit model has no
// hydraulics.
DrillModel InFeedPressure(const DrillModel& model,
                          const std::string& file,
                          const std::string& task);

// Whether `id` is a model rock id: lower-case letters, digits and underscores, not empty.
bool IsRockId(const std::string& id);

// A rock id for any name a table gives a rock: letters lower-cased, every run of other
// characters one underscore, none at either end ("SWG/4" -> "swg_4", "Sandy Shale" ->
// "sandy_shale"); "rock" when nothing is left.
std::string RockIdFromName(const std::string& name);

// The display name of a rock: its own, or the id with underscores as spaces and words
// capitalised ("sandy_shale" -> "Sandy Shale").
std::string DisplayName(const std::string& rock_id, const Rock& rock);

}  // namespace drillkit::model

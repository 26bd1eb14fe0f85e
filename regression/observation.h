#pragma once

#include <optional>
#include <string>

#include "acquisition/quantity.h"
#include "model/drill_model.h"
#include "model/strata.h"

namespace drillkit::regression {

// Which quantities a table of observations holds for W and the rotation load. The thesis's
// rig logs feed pressure and rotation pressure (psi); rigs with a load cell and a torque
// meter log weight on bit (klbf internally) and torque (ft lbf), as the Volve depth logs do.
struct ObservedQuantities {
  acquisition::Quantity w = acquisition::Quantity::kFeedPressure;
  acquisition::Quantity rotation = acquisition::Quantity::kRotationPressure;
  bool operator==(const ObservedQuantities&) const = default;
};

// The observations CSV's columns for W, the rotation load and the load less friction, and
// their standard deviations, with the unit in the name: feed_psi / rot_psi / dist_psi (and
// feed_sd_psi ...), or wob_klbf / torque_ft_lbf / dist_ft_lbf (wob_sd_klbf ...).
struct ObservationColumns {
  std::string w, w_sd, rotation, rotation_sd, dist, dist_sd;
};
ObservationColumns ColumnsFor(const ObservedQuantities& quantities);

// A state: set-points held, bit on bottom (or turning in air). start_s / end_s bound the
// plateau; the steady window is [steady_from_s, steady_to_s]. A depth interval of a
// production log is a state with stepped "depth" and test 0.
struct State {
  int test = 0;         // states of one test share the held variable
  std::string stepped;  // "feed", "speed" or "depth": how this state was delimited
  double start_s = 0.0;
  double end_s = 0.0;
  double steady_from_s = 0.0;
  double steady_to_s = 0.0;
};

// One observation: a state's steady window (or a depth interval) averaged; tables 5.1-5.4
// fit these. W, rotation and dist are in the internal unit of the table's quantities
// (ObservedQuantities): psi for the thesis's rig.
struct Observation {
  State state;
  double depth_ft = 0.0;  // mean hole depth over the samples
  double depth_from_ft = 0.0, depth_to_ft = 0.0;
  std::string rock;
  double w = 0.0, w_sd = 0.0;
  double rpm = 0.0, rpm_sd = 0.0;
  double rpm_setpoint = 0.0;  // the rotary set-point's mean, NaN when not recorded
  double rotation = 0.0, rotation_sd = 0.0;
  double dist = 0.0, dist_sd = 0.0;  // rotation less the friction line (eq 5.9)
  double rate_ft_per_hr = 0.0, rate_sd_ft_per_hr = 0.0;
  double rn_in_per_rev = 0.0, rn_sd_in_per_rev = 0.0;
  // RMS acceleration per axis (NaN without the channel), and the bailing air pressure's
  // mean (NaN without it or where its transducer was invalid).
  double vibration_axial_rms_g = 0.0;
  double vibration_transverse_rms_g = 0.0;
  double vibration_longitudinal_rms_g = 0.0;
  double bailing_air_psi = 0.0;
  int samples = 0;
  double valid_fraction = 0.0;  // of the samples with a known R
};

// One sample to average into an observation; NaN where unknown (skipped per value).
struct ObservationSample {
  double depth_ft;
  double w, rpm, rpm_setpoint, rotation;
  double rate_ft_per_hr, rn_in_per_rev;
  double vibration_g[3];  // axial, transverse, longitudinal
  double bailing_air_psi;
};

// Means and sample standard deviations of the samples added. The dist of eq 5.9 is the
// rotation load less the friction line at the sample's speed: linear in both, so its mean and
// spread come from their sums once the line is known (Finish), and a stage may average its
// samples before the line is fitted.
class ObservationAccumulator {
 public:
  void Add(const ObservationSample& sample);
  int samples() const { return samples_; }
  // The observation of `state`; its rock from `strata` at the mean depth (none outside the
  // strata's column), its depth span `from_ft` to `to_ft` when given (a depth interval), else
  // the span of the samples; dist from `friction` (NaN without one).
  Observation Finish(const State& state,
                     const model::Strata& strata,
                     const std::optional<model::RotationFriction>& friction) const;
  Observation Finish(const State& state,
                     const model::Strata& strata,
                     double from_ft,
                     double to_ft,
                     const std::optional<model::RotationFriction>& friction) const;

 private:
  // Sums of the deviations from the first value (as LoadAndSpeed's): a spread small beside
  // its mean keeps its digits (2e-15 of a state's P_dist spread where plain sums of squares
  // lost 5e-9).
  struct Stat {
    double first = 0.0, sum = 0.0, sum2 = 0.0;
    int n = 0;
    void Add(double v);
    double Mean() const;
    double Sd() const;
  };
  // The rotation load and the speed where both are known, as deviations from the first such
  // sample (so that dist's spread keeps its digits beside a large load).
  struct LoadAndSpeed {
    int n = 0;
    double load0 = 0.0, speed0 = 0.0;
    double load = 0.0, speed = 0.0, load2 = 0.0, speed2 = 0.0, load_speed = 0.0;
    void Add(double load_value, double speed_value);
    // The mean and standard deviation of load - (offset + per_rpm speed).
    void Dist(const model::RotationFriction& friction, double& mean, double& sd) const;
  };
  Stat w_, rpm_, rpm_setpoint_, rotation_, rate_, rn_, depth_, squares_[3], air_;
  LoadAndSpeed load_speed_;
  double low_ft_ = 0.0, high_ft_ = 0.0;
  int samples_ = 0;
};

}  // namespace drillkit::regression

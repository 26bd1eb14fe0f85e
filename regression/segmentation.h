#pragma once

#include <string>
#include <vector>

#include "model/strata.h"
#include "regression/analysis_series.h"

namespace drillkit::regression {

// How the states of a test are found in the 10 Hz series (section 5.1).
struct SegmentationSettings {
  // States hold for about 30 s (section 5.1): a plateau outside [min, max] is a transition or
  // normal drilling between tests, not a state.
  double min_state_s = 25.0;
  double max_state_s = 35.0;
  double transient_s = 5.0;  // the first 5 s of a state are transient (section 5.1)
  double tail_s = 2.0;       // the delay-compensated depth FIR looks 1.6 s ahead
  // A step: the set-point (or, without one, the measured value's 1 s mean) moves this far
  // from the current plateau's level.
  double feed_step_psi = 100.0;
  double speed_step_rpm = 5.0;
};

// A state: set-points held, bit on bottom. start_s / end_s bound the plateau; the steady
// window is [start_s + transient_s, end_s - tail_s].
struct State {
  int test = 0;         // states of one test share the held variable
  std::string stepped;  // "feed" or "speed": which variable changed into this state
  double start_s = 0.0;
  double end_s = 0.0;
  double steady_from_s = 0.0;
  double steady_to_s = 0.0;
};

// What the detector decided and why, for the user to check (one line each).
struct SegmentationReport {
  std::vector<State> states;
  std::vector<std::string> decisions;
  bool used_feed_setpoint = false;
  bool used_speed_setpoint = false;
};

// Finds states in `series`: plateaus of the set-point channels where the series has them
// (named rotary_speed_setpoint / feed_setpoint among its other channels), of the measured W
// and N otherwise, ended by steps and by the bit leaving the bottom.
SegmentationReport FindStates(const AnalysisSeries& series,
                              const SegmentationSettings& settings = {});

// One observation: a state's steady window averaged (tables 5.1-5.4 fit these).
struct Observation {
  State state;
  double depth_ft = 0.0;
  std::string rock;
  double feed_psi = 0.0, feed_sd_psi = 0.0;
  double rpm = 0.0, rpm_sd = 0.0;
  double rot_psi = 0.0, rot_sd_psi = 0.0;
  double dist_psi = 0.0, dist_sd_psi = 0.0;
  double rate_ft_per_hr = 0.0, rate_sd_ft_per_hr = 0.0;
  double rn_in_per_rev = 0.0, rn_sd_in_per_rev = 0.0;
  // RMS acceleration per axis over the window (NaN without the channel), and the bailing
  // air pressure's mean (NaN without it).
  double vibration_axial_rms_g = 0.0;
  double vibration_transverse_rms_g = 0.0;
  double vibration_longitudinal_rms_g = 0.0;
  double bailing_air_psi = 0.0;
  int samples = 0;
  double valid_fraction = 0.0;  // of the window's samples with a known R
};

std::vector<Observation> Observe(const AnalysisSeries& series,
                                 const std::vector<State>& states,
                                 const model::Strata& strata);

}  // namespace drillkit::regression

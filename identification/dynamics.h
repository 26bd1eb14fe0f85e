#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/drill_model.h"

namespace drillkit::identification {

// The 200 Hz dynamics series of section 6.2: the 1 kHz recording's rotary speed, feed
// pressure and their set-points through the 4th-order Butterworth at 50 Hz and decimated by
// 5. The set-points go through the same filter as the responses, so a fitted delay between
// them is the plant's alone: the filter's own delay cancels.
struct DynamicsSeries {
  double rate_hz = 200.0;
  std::vector<double> rpm, feed_psi;
  std::vector<double> rpm_setpoint, feed_setpoint_psi;  // empty when the map has none
  std::string filters;                                  // what was applied, for reports
};

// Throws drillkit::InputError naming the recording when its rate is not a whole multiple
// (2 or more) of 200 Hz, or the map lacks rotary speed or feed pressure.
DynamicsSeries DeriveDynamicsSeries(const std::string& recording_path, const std::string& map_path);

// A step of a level between two plateaus: samples [start, end) of the series are the fit
// window (from `before_s` ahead of the step to the next step, at most `max_window_s`).
struct Step {
  std::size_t at = 0;  // the first sample off the old plateau
  std::size_t start = 0, end = 0;
  double from = 0.0, to = 0.0;
};

struct StepSettings {
  double min_step = 5.0;    // level change that makes a step (rev/min or psi)
  double tolerance = 0.05;  // a plateau's 0.2 s means stay within this of each other
  double min_hold_s = 1.0;  // plateaus at least this long
  double before_s = 0.5;    // window start ahead of the step
  double max_window_s = 10.0;
};

// Steps of `level` (a set-point, or a measured response where none was recorded).
std::vector<Step> FindSteps(const std::vector<double>& level,
                            double rate_hz,
                            const StepSettings& settings);

// One actuator fit: parameters with standard errors (the covariance scaled by the residual
// variance), fit % = 100 (1 - ||y - y_hat|| / ||y - mean y||), the residuals' lag-1
// autocorrelation, and what was assumed.
struct ParameterFit {
  std::string name;
  double value = 0.0;
  double se = 0.0;
};

// One step's window, measured and as fitted (for figure 6.2's comparison).
struct StepResponse {
  std::vector<double> time_s;  // from the window's start
  std::vector<double> setpoint, measured, fitted;
};

struct ActuatorFit {
  std::string model;  // "second order plus delay (eq 6.2)" ...
  std::vector<StepResponse> responses;  // empty where the set-point was not recorded
  std::vector<ParameterFit> parameters;
  int steps = 0;
  int samples = 0;
  double fit_percent = 0.0;
  double residual_lag1 = 0.0;  // NaN where not computed
  bool delay_assumed = false;  // true: delay and gain were not fitted (no set-point)
  std::vector<std::string> notes;
  double Value(const std::string& name) const;
};

// The rotary actuator N/N_ref = g wn^2 e^(-d s) / (s^2 + 2 zeta wn s + wn^2) (eq 6.2),
// fitted by Ceres to every step of the speed set-point jointly, the delay a continuous
// parameter (the set-point interpolated by Ceres' cubic interpolator) in [0, 2] s. Starts
// from the rise, overshoot and first crossing of the first step, then a coarse delay sweep.
// Throws drillkit::NoResultError without a set-point or without steps.
ActuatorFit FitRotaryActuator(const DynamicsSeries& series, const StepSettings& settings = {});

// The feed actuator W/W_ref = g e^(-d s) / (tau s + 1) (eq 6.4), likewise. Without the feed
// set-point, tau comes from the response alone (W = W0 + A (1 - e^(-(t - t0)/tau)) after
// its first crossing) and the delay is `assumed_delay_s`, said so in the notes.
ActuatorFit FitFeedActuator(const DynamicsSeries& series,
                            double assumed_delay_s,
                            const StepSettings& settings = {.min_step = 100.0, .tolerance = 1.0});

}  // namespace drillkit::identification

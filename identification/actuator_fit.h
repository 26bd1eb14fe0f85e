#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fitting/estimate.h"
#include "identification/dynamics_series.h"
#include "identification/steps.h"

namespace drillkit::identification {

// One actuator fit: parameters with standard errors (the covariance scaled by the residual
// variance), fit % = 100 (1 - ||y - y_hat|| / ||y - mean y||), the residuals' lag-1
// autocorrelation, and what was assumed.
using fitting::Estimate;

// N/N_ref = gain wn^2 e^(-delay s) / (s^2 + 2 zeta wn s + wn^2) (eq 6.2).
struct RotaryEstimates {
  Estimate wn_rad_per_s, zeta, delay_s, gain;
};
// W/W_ref = gain e^(-delay s) / (tau s + 1) (eq 6.4).
struct FeedEstimates {
  Estimate tau_s, delay_s, gain;
};

// One step's window, measured and as fitted (for figure 6.2's comparison).
struct StepResponse {
  std::vector<double> time_s;  // from the window's start
  std::vector<double> setpoint, measured, fitted;
};

struct ActuatorFit {
  std::string model;                    // "second order plus delay (eq 6.2)" ...
  std::vector<StepResponse> responses;  // empty where the set-point was not recorded
  std::vector<Estimate> parameters;
  int steps = 0;
  int samples = 0;
  double fit_percent = 0.0;
  double residual_lag1 = 0.0;  // NaN where not computed
  bool delay_assumed = false;  // true: delay and gain were not fitted (no set-point)
  std::vector<std::string> notes;
  // The estimate named `name`, if the fit has it (the typed accessors are the code's way in).
  std::optional<Estimate> Find(const std::string& name) const;
  // The parameters of eq 6.2 (a rotary fit) or eq 6.4 (a feed fit), none for the other kind.
  std::optional<RotaryEstimates> Rotary() const;
  std::optional<FeedEstimates> Feed() const;
};

// The rotary actuator N/N_ref = g wn^2 e^(-d s) / (s^2 + 2 zeta wn s + wn^2) (eq 6.2),
// fitted to every step of the speed set-point jointly from its exact response to the
// set-point held between samples (DelayedLag: zero-order hold, the delay a continuous
// parameter in [0, 2] s), by Levenberg-Marquardt on the exact Jacobian. Starts from the rise,
// overshoot and first crossing of the first step, then the delay's profile over 0-1 s in
// 50 ms steps with the gain at its best for each.
// Throws drillkit::NoResultError without a set-point or without steps.
ActuatorFit FitRotaryActuator(const DynamicsSeries& series, const StepSettings& settings = {});

// The feed actuator W/W_ref = g e^(-d s) / (tau s + 1) (eq 6.4), likewise. Without the feed
// set-point, tau comes from the response alone (W = W0 + A (1 - e^(-(t - t0)/tau)) after
// its first crossing) and the delay is `assumed_delay_s`, said so in the notes.
ActuatorFit FitFeedActuator(const DynamicsSeries& series,
                            double assumed_delay_s,
                            const StepSettings& settings = {.min_step = 100.0, .tolerance = 1.0});

}  // namespace drillkit::identification

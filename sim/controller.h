#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "model/rock_likelihood.h"

namespace drillkit::sim {

// The two regulation modes of section 7.2.
enum class Mode {
  kPenetrationPerRev,  // regulate R/N at its preset (mode 1, the default)
  kRotationPressure,   // regulate P_rot at its preset (mode 2)
};
const char* ModeName(Mode mode);  // "rn" or "prot"

// What the minor loop of eq. 7.2 applies to the measured output y. The thesis prints
// Kv / (1 + Tn s) but calls it "a derivative controller in series with a first order low
// pass filter" (docs/validation.md, the minor loop); both readings are offered.
enum class MinorLoop {
  kDerivative,  // Kv s / (1 + Tn s) y: the text's reading (the default)
  kLag,         // Kv / (1 + Tn s) y: eq. 7.2 as printed
};

// How Ki carries over to the 10 Hz discrete controller.
enum class IntegralGain {
  kPerSecond,  // I[k+1] = I[k] + Ki T e[k]: Ki is the continuous gain of eq. 7.2
  kPerSample,  // I[k+1] = I[k] + Ki e[k]
};

// One feedback loop of fig. 7.3: error filter, PI on the filtered error, minor loop on y.
// Gains are in psi of feed demand per unit of the loop's output: per in/rev for the R/N
// loop, per psi for the P_rot loop (Ki also per second when kPerSecond).
struct LoopSettings {
  double kp = 0.0;  // >= 0
  double ki = 0.0;  // >= 0
  double kv = 0.0;  // >= 0
  // Single-pole low-pass on the error, H(s) = 1 / (1 + s / (2 pi f)), discretised exactly
  // (impulse invariance of the pole): a = e^(-2 pi f T). > 0; absent: the kind's default
  // (ErrorFilterHz).
  std::optional<double> error_filter_hz = std::nullopt;
  // Tn of the minor loop, s (> 0); the thesis gives no value.
  double minor_filter_s = 0.1;
  // The minor loop's output is clamped to +- this, psi (> 0): derivative limiting.
  double minor_limit_psi = 1000.0;
};

// What sets the R/N loop's gains (docs/control.md).
enum class ControllerKind {
  kThesis,     // fixed gains, sections 7.2 and 8.2
  kScheduled,  // gains divided by the local plant gain, from the rock's identified exponent
  kAdaptive,   // the same division, the exponent estimated on line by recursive least squares
};
const char* ControllerKindName(ControllerKind kind);  // "thesis", "scheduled", "adaptive"

// The R/N loop's static plant gain is d(R/N)/dW = x (R/N) / W (eq. 5.2 at fixed N): it
// changes several-fold between rocks and with N. The scheduled and adaptive kinds multiply
// the R/N loop's kp, ki and kv by reference_gain / g, with g = x (R/N) / W estimated each
// sample from the measured R/N and W, so the loop gain stays where the gains were tuned
// (they act unchanged where g equals the reference).
struct ScheduleSettings {
  double reference_gain_in_per_rev_per_psi = 2.0e-4;  // > 0
  // The rock at the bit is known (the column the controller believes, read at the depth) and its
  // identified x used; false: every rock is unknown.
  bool rock_known = true;
  double fallback_exponent = 0.75;  // x when the rock at the bit is unknown, > 0
  // ln g passes a first-order lag of this time constant (> 0), so the gains move smoothly.
  double estimate_lag_s = 1.0;
  // The multiplier is held within [min_scale, max_scale] (0 < min <= 1 <= max). The range
  // covers the plants a re-fit from a short log can give: over the Delta Mine rocks with K
  // x0.3 to x3, x and y +-0.15, at 20-130 rev/min, the multiplier an operating point with W*
  // in 100-3000 psi needs runs 0.058 (Anvil Rock Sandstone, x + 0.15, y + 0.15, 130 rev/min)
  // to 3.3 (Lawson Shale, x - 0.15, y + 0.15); the bounds leave a factor 3 either side for
  // the estimate's transients. The nominal model needs 0.24-1.6.
  double min_scale = 0.02;
  double max_scale = 10.0;
  // W below this is not used to estimate g (the bit barely loaded), psi > 0. A rock 3x
  // faster than its model can need 35-50 psi for the preset; with 100 psi here the gain
  // stayed at its last estimate above that, 8x too high, and the feed swung 70-90 psi in
  // such rocks (issue 16's ensemble).
  double min_feed_psi = 10.0;
  // Override of the R/N loop by the rotation pressure (min-select): entering a harder rock
  // R/N falls and the loop raises the feed, but the switch to P_rot regulation acts only
  // once P_rot is over its maximum and then after the actuator's delay and lag, which holds
  // P_rot over its maximum for a second or more (the thesis's own gains do the same). With
  // the override, the R/N loop's demand is capped at the feed that brings P_rot to its
  // preset, W + (P_rot preset - P_rot) / (b P_rot / W) from the measured W and P_rot, with b
  // the rock's exponent of P_dist = a W^b (table 5.4; an overestimate of the slope, so the
  // cap approaches from below).
  bool rot_override = true;
  double fallback_dist_exponent = 0.7;  // b when the rock at the bit is unknown, > 0
};

// Recursive least squares with forgetting on ln(R/N) = c + x lag(ln W), the measured W
// passed through the measurement lag so that it lines up with the filtered R (section 7.6).
// The intercept c takes up the rock's K and the speed; x is the exponent of the schedule.
// The same on ln P_dist = ln a + b lag(ln W) (table 5.4; P_dist measured through the same
// lag) gives the override's b, so the adaptive kind reads nothing of the rock from the
// strata. Both exponents are held within [min_exponent, max_exponent].
struct AdaptiveSettings {
  double forgetting = 0.98;   // per sample, in (0, 1]
  double min_exponent = 0.3;  // x is held within [min, max], > 0
  double max_exponent = 1.5;
  double excitation_ln_feed = 2e-3;  // |change of lag(ln W)| per sample below this: no update
  double initial_variance = 10.0;    // of x at the start, > 0
  double measurement_lag_s = 0.1;    // the R measurement's lag (section 7.6), > 0
};

// Feed-forward from a strata column known ahead (section 4.4): when the bit is less than
// lead_s of drilling above an interface into a rock that needs less feed for the R/N preset,
// the demand is capped at that rock's W for the preset at the measured speed (eq. 5.2
// solved for W). The cap holds until the bit is lead_s into the new rock (each widened by
// depth_margin_ft); the loop then takes over from the capped demand.
struct FeedForwardSettings {
  bool enabled = false;
  double lead_s = 0.8;  // > 0
  // How far the known interfaces may be off, ft (>= 0): the cap starts this much earlier
  // and holds this much longer.
  double depth_margin_ft = 0.0;
  // And by this many of each interface's standard deviation where the known column gives one
  // (its layers' top_sd_ft, from drillkit recognize over neighbouring holes), >= 0.
  double interface_sd_margin = 2.0;
};

// Where the scheduled kinds learn the rock at the bit: the column the controller believes (the
// scenario's known strata, or its strata), or recognised on-line from the loop's own
// measurements against the model's laws (docs/recognition.md, "On line").
enum class RockSource { kStrata, kRecognized };

// The on-line recognition: the forward filter of the depth HMM over the model's rocks and an
// unknown rock, advanced at each controller sample while the bit drills.
struct OnlineRecognitionSettings {
  double mean_layer_ft = 5.0;   // the layer-thickness prior, > 0
  double unknown_z = 3.0;       // > 0
  double unknown_prior = 0.05;  // in (0, 1)
  model::LawSpreads spreads;
};

// The controller of sections 7.2-7.3 and 8.2.
struct ControllerSettings {
  ControllerKind kind = ControllerKind::kThesis;
  double period_s = 0.1;                  // 10 Hz (section 7.3.5), > 0
  double rn_preset_in_per_rev = 0.5;      // mode 1 set-point, > 0
  double rn_hysteresis_in_per_rev = 0.1;  // epsilon of section 7.2.4, >= 0
  double rot_max_psi = 3200.0;            // mode 1 -> 2 when P_rot exceeds it, > 0
  double rot_preset_psi = 2800.0;         // mode 2 set-point, > 0
  double feed_max_psi = 3000.0;           // saturation of the feed demand, > feed_min_psi
  double feed_min_psi = 0.0;              // >= 0
  LoopSettings rn_loop;
  LoopSettings rot_loop;
  MinorLoop minor_loop = MinorLoop::kDerivative;
  // The readings that reproduce chapter 8 (docs/validation.md): Ki per sample, and the
  // demand computed from one sample written at the next.
  IntegralGain integral_gain = IntegralGain::kPerSample;
  // Samples between reading the inputs and writing the output (0: computed and written at
  // the same instant; 1: written one period later).
  int computation_delay_samples = 1;
  ScheduleSettings schedule;
  AdaptiveSettings adaptive;
  FeedForwardSettings feed_forward;
  RockSource rock_source = RockSource::kStrata;
  OnlineRecognitionSettings recognition;

  // Throws drillkit::Error naming the first invalid field.
  void Validate() const;
};

// The error filter's cutoff in force for `loop` under `kind`: its own, or the kind's default.
// The thesis's controller: 1 Hz. Section 8.2 prints 50 Hz, which at 10 Hz sampling keeps e^-31
// of the filter's memory per sample and filters nothing; 1 Hz is the reading that reproduces
// every behaviour section 8.2 reports for figures 8.3-8.6, 8.4's "much longer settling" in
// Sandy Shale included (docs/validation.md; the printed 50 Hz is the setting). The scheduled
// and adaptive kinds, which the thesis does not have: 50 Hz, no filter. The 1 Hz filter's lag
// cost them 4 of the 200 plants of the ensemble acceptance (191 met the targets against 195;
// docs/control.md).
double ErrorFilterHz(const LoopSettings& loop, ControllerKind kind);

// Section 7.2.4's switching logic as one transition function. `rn_in_per_rev` and
// `rot_psi` are the values the switch sees (the filtered errors turned back into levels).
//   rn mode   & R/N < preset      & P_rot > max  -> prot mode
//   prot mode & R/N > preset + eps               -> rn mode
Mode NextMode(Mode current, double rn_in_per_rev, double rot_psi, const ControllerSettings& s);

// Inputs at one sample instant.
struct ControllerInputs {
  double rn_in_per_rev = 0.0;
  double rot_psi = 0.0;
  double feed_psi = 0.0;  // measured W, for the gain estimate
  // The identified x of the rock at the bit; NaN when the rock is unknown.
  double exponent = std::numeric_limits<double>::quiet_NaN();
  // The b of P_dist = a W^b of the rock at the bit; NaN when the rock is unknown.
  double dist_exponent = std::numeric_limits<double>::quiet_NaN();
  // The strata feed-forward's ceiling on the demand, psi (+infinity: none).
  double feed_cap_psi = std::numeric_limits<double>::infinity();
  // The measured (filtered) P_dist, for the adaptive kind's estimate of b; NaN: not known.
  double dist_psi = std::numeric_limits<double>::quiet_NaN();
};

// Recursive least squares with forgetting on the line y = theta[0] + theta[1] phi.
struct LineEstimate {
  double theta[2] = {0.0, 0.0};
  double covariance[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
  bool started = false;  // theta[0] set from the first data
};

// The on-line estimate of the R/N loop's plant gain.
struct GainEstimate {
  double ln_gain = 0.0;  // lag of ln(x (R/N) / W)
  bool started = false;  // false until W first exceeds the schedule's min_feed_psi
  double scale = 1.0;    // the multiplier in force on the R/N gains
  // The adaptive kind's estimates: (c, x) of ln(R/N), (ln a, b) of ln P_dist, both on
  // lag(ln W).
  LineEstimate rate;
  LineEstimate dist;
  double lagged_ln_feed = 0.0;
  double exponent = 0.0;       // the x in use
  double dist_exponent = 0.0;  // the b the adaptive kind's override uses
};

struct LoopState {
  double filtered_error = 0.0;
  double integral_psi = 0.0;
  double minor_psi = 0.0;
  double previous_output = 0.0;  // y at the previous sample, for the derivative
};

struct ControllerState {
  Mode mode = Mode::kPenetrationPerRev;
  LoopState rn;
  LoopState rot;
  double demand_psi = 0.0;          // the last computed W demand
  std::vector<double> pending_psi;  // demands waiting out the computation delay
  bool switched = false;            // the last Update changed the mode
  GainEstimate gain;
};

// The two-mode feed-pressure controller. Immutable; state in ControllerState. Each Update
// is one sample: both error filters and minor loops run in both modes (the switch reads
// the R/N loop's filtered error while in P_rot mode); the active loop's PI acts, with
// conditional integration as anti-windup (the integral is not advanced while the demand is
// saturated in the direction of the error); the idle loop's integral tracks the applied
// demand (external reset), and on a switch the new loop's integral is preloaded so that the
// demand does not jump. Held at a cap (the scheduled kinds' override, the feed-forward),
// the integral is back-calculated to hold the demand there, within the feed range.
class Controller {
 public:
  explicit Controller(const ControllerSettings& settings);

  // The state at the start of a run, in R/N mode with the demand at `demand_psi`.
  ControllerState Initial(double demand_psi, const ControllerInputs& inputs) const;
  // One sample: returns the feed demand to hold until the next sample (psi).
  double Update(ControllerState& state, const ControllerInputs& inputs) const;

  const ControllerSettings& settings() const { return settings_; }

 private:
  double IntegralStep(const LoopSettings& loop, double error) const;
  // Advances the gain estimate and returns the R/N gains' multiplier (1 for kThesis).
  double Scale(GainEstimate& gain, const ControllerInputs& inputs) const;
  void UpdateExponents(GainEstimate& gain, double ln_rn, double ln_feed, double dist_psi) const;
  double MinorOutput(const LoopSettings& loop, LoopState& state, double y) const;

  ControllerSettings settings_;
  double rn_error_keep_;   // e^(-2 pi f T) of the R/N loop's error filter
  double rot_error_keep_;  // same, P_rot loop
  double estimate_keep_;   // e^(-T / estimate_lag_s)
  double feed_lag_keep_;   // e^(-T / measurement lag), for the adaptive regressor
};

}  // namespace drillkit::sim

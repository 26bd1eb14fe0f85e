#pragma once

#include <string>
#include <vector>

namespace drillkit::sim {

// The two regulation modes of section 7.2.
enum class Mode {
  kPenetrationPerRev,  // regulate R/N at its preset (mode 1, the default)
  kRotationPressure,   // regulate P_rot at its preset (mode 2)
};
const char* ModeName(Mode mode);  // "rn" or "prot"

// What the minor loop of eq. 7.2 applies to the measured output y. The thesis prints
// Kv / (1 + Tn s) but calls it "a derivative controller in series with a first order low
// pass filter" (READING-NOTES.md); both readings are offered.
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
  // Single-pole low-pass on the error, H(s) = 1 / (1 + s / (2 pi f)); section 8.2 says
  // 50 Hz. Discretised exactly (impulse invariance of the pole): a = e^(-2 pi f T).
  double error_filter_hz = 50.0;  // > 0
  // Tn of the minor loop, s (> 0); the thesis gives no value.
  double minor_filter_s = 0.1;
  // The minor loop's output is clamped to +- this, psi (> 0): derivative limiting.
  double minor_limit_psi = 1000.0;
};

// The controller of sections 7.2-7.3 and 8.2.
struct ControllerSettings {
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

  // Throws drillkit::Error naming the first invalid field.
  void Validate() const;
};

// Section 7.2.4's switching logic as one transition function. `rn_in_per_rev` and
// `rot_psi` are the values the switch sees (the filtered errors turned back into levels).
//   rn mode   & R/N < preset      & P_rot > max  -> prot mode
//   prot mode & R/N > preset + eps               -> rn mode
Mode NextMode(Mode current, double rn_in_per_rev, double rot_psi, const ControllerSettings& s);

// Inputs at one sample instant.
struct ControllerInputs {
  double rn_in_per_rev = 0.0;
  double rot_psi = 0.0;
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
};

// The two-mode feed-pressure controller. Immutable; state in ControllerState. Each Update
// is one sample: both error filters and minor loops run in both modes (the switch reads
// the R/N loop's filtered error while in P_rot mode); the active loop's PI acts, with
// conditional integration as anti-windup (the integral is not advanced while the demand is
// saturated in the direction of the error); the idle loop's integral tracks the applied
// demand (external reset), and on a switch the new loop's integral is preloaded so that the
// demand does not jump.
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
  double MinorOutput(const LoopSettings& loop, LoopState& state, double y) const;

  ControllerSettings settings_;
  double rn_error_keep_;   // e^(-2 pi f T) of the R/N loop's error filter
  double rot_error_keep_;  // same, P_rot loop
};

}  // namespace drillkit::sim

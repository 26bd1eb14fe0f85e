#include "sim/controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace drillkit::sim {
namespace {

void Require(bool ok, const std::string& field, const char* expected) {
  if (!ok) throw Error("controller setting " + field + ": expected " + expected);
}

void ValidateLoop(const LoopSettings& loop, const std::string& name) {
  const auto finite_non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  Require(finite_non_negative(loop.kp), name + ".kp", "a finite gain >= 0");
  Require(finite_non_negative(loop.ki), name + ".ki", "a finite gain >= 0");
  Require(finite_non_negative(loop.kv), name + ".kv", "a finite gain >= 0");
  Require(!loop.error_filter_hz ||
              (std::isfinite(*loop.error_filter_hz) && *loop.error_filter_hz > 0.0),
          name + ".error_filter_hz", "a positive frequency");
  Require(std::isfinite(loop.minor_filter_s) && loop.minor_filter_s > 0.0, name + ".minor_filter_s",
          "a positive time constant");
  Require(std::isfinite(loop.minor_limit_psi) && loop.minor_limit_psi > 0.0,
          name + ".minor_limit_psi", "a positive limit");
}

double Keep(double cutoff_hz, double period_s) {
  return std::exp(-2.0 * std::numbers::pi * cutoff_hz * period_s);
}

void ValidateSchedule(const ScheduleSettings& s) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(positive(s.reference_gain_in_per_rev_per_psi),
          "schedule.reference_gain_in_per_rev_per_psi", "a positive gain");
  Require(positive(s.fallback_exponent), "schedule.fallback_exponent", "a positive exponent");
  Require(positive(s.estimate_lag_s), "schedule.estimate_lag_s", "a positive time constant");
  Require(positive(s.min_scale) && s.min_scale <= 1.0, "schedule.min_scale", "a value in (0, 1]");
  Require(std::isfinite(s.max_scale) && s.max_scale >= 1.0, "schedule.max_scale", "a value >= 1");
  Require(positive(s.min_feed_psi), "schedule.min_feed_psi", "a positive pressure");
  Require(positive(s.fallback_dist_exponent), "schedule.fallback_dist_exponent",
          "a positive exponent");
}

void ValidateAdaptive(const AdaptiveSettings& a) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(positive(a.forgetting) && a.forgetting <= 1.0, "adaptive.forgetting",
          "a factor in (0, 1]");
  Require(positive(a.min_exponent), "adaptive.min_exponent", "a positive exponent");
  Require(std::isfinite(a.max_exponent) && a.max_exponent >= a.min_exponent,
          "adaptive.max_exponent", "an exponent >= min_exponent");
  Require(std::isfinite(a.excitation_ln_feed) && a.excitation_ln_feed >= 0.0,
          "adaptive.excitation_ln_feed", "a value >= 0");
  Require(positive(a.initial_variance), "adaptive.initial_variance", "a positive variance");
  Require(positive(a.measurement_lag_s), "adaptive.measurement_lag_s", "a positive time constant");
}

}  // namespace

double ErrorFilterHz(const LoopSettings& loop, ControllerKind kind) {
  if (loop.error_filter_hz) return *loop.error_filter_hz;
  return kind == ControllerKind::kThesis ? 1.0 : 50.0;
}

const char* ControllerKindName(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kThesis:
      return "thesis";
    case ControllerKind::kScheduled:
      return "scheduled";
    case ControllerKind::kAdaptive:
      return "adaptive";
  }
  return "thesis";
}

const char* ModeName(Mode mode) {
  return mode == Mode::kPenetrationPerRev ? "rn" : "prot";
}

void ControllerSettings::Validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(positive(period_s), "period_s", "a positive period");
  Require(positive(rn_preset_in_per_rev), "rn_preset_in_per_rev", "a positive preset");
  Require(std::isfinite(rn_hysteresis_in_per_rev) && rn_hysteresis_in_per_rev >= 0.0,
          "rn_hysteresis_in_per_rev", "a value >= 0");
  Require(positive(rot_max_psi), "rot_max_psi", "a positive pressure");
  Require(positive(rot_preset_psi), "rot_preset_psi", "a positive pressure");
  Require(std::isfinite(feed_min_psi) && feed_min_psi >= 0.0, "feed_min_psi", "a value >= 0");
  Require(positive(feed_max_psi) && feed_max_psi > feed_min_psi, "feed_max_psi",
          "a pressure above feed_min_psi");
  Require(computation_delay_samples >= 0 && computation_delay_samples <= 10,
          "computation_delay_samples", "0 to 10 samples");
  ValidateLoop(rn_loop, "rn_loop");
  ValidateLoop(rot_loop, "rot_loop");
  ValidateSchedule(schedule);
  ValidateAdaptive(adaptive);
  Require(std::isfinite(feed_forward.lead_s) && feed_forward.lead_s > 0.0, "feed_forward.lead_s",
          "a positive time");
  Require(std::isfinite(feed_forward.depth_margin_ft) && feed_forward.depth_margin_ft >= 0.0,
          "feed_forward.depth_margin_ft", "a depth >= 0");
  Require(
      std::isfinite(feed_forward.interface_sd_margin) && feed_forward.interface_sd_margin >= 0.0,
      "feed_forward.interface_sd_margin", "a number >= 0");
  const OnlineRecognitionSettings& r = recognition;
  Require(std::isfinite(r.mean_layer_ft) && r.mean_layer_ft > 0.0, "recognition.mean_layer_ft",
          "a positive depth");
  Require(std::isfinite(r.unknown_z) && r.unknown_z > 0.0, "recognition.unknown_z",
          "a positive number");
  Require(r.unknown_prior > 0.0 && r.unknown_prior < 1.0, "recognition.unknown_prior",
          "a share in (0, 1)");
  Require(std::isfinite(r.spreads.default_sd_ln) && r.spreads.default_sd_ln > 0.0,
          "recognition.default_sd_ln", "a positive spread");
}

Mode NextMode(Mode current, double rn_in_per_rev, double rot_psi, const ControllerSettings& s) {
  if (current == Mode::kPenetrationPerRev && rn_in_per_rev < s.rn_preset_in_per_rev &&
      rot_psi > s.rot_max_psi) {
    return Mode::kRotationPressure;
  }
  if (current == Mode::kRotationPressure &&
      rn_in_per_rev > s.rn_preset_in_per_rev + s.rn_hysteresis_in_per_rev) {
    return Mode::kPenetrationPerRev;
  }
  return current;
}

Controller::Controller(const ControllerSettings& settings)
    : settings_((settings.Validate(), settings)),
      rn_error_keep_(Keep(ErrorFilterHz(settings.rn_loop, settings.kind), settings.period_s)),
      rot_error_keep_(Keep(ErrorFilterHz(settings.rot_loop, settings.kind), settings.period_s)),
      estimate_keep_(std::exp(-settings.period_s / settings.schedule.estimate_lag_s)),
      feed_lag_keep_(std::exp(-settings.period_s / settings.adaptive.measurement_lag_s)) {}

ControllerState Controller::Initial(double demand_psi, const ControllerInputs& inputs) const {
  ControllerState state;
  state.mode = Mode::kPenetrationPerRev;
  state.demand_psi = std::clamp(demand_psi, settings_.feed_min_psi, settings_.feed_max_psi);
  state.rn.filtered_error = settings_.rn_preset_in_per_rev - inputs.rn_in_per_rev;
  state.rn.previous_output = inputs.rn_in_per_rev;
  state.rot.filtered_error = settings_.rot_preset_psi - inputs.rot_psi;
  state.rot.previous_output = inputs.rot_psi;
  if (settings_.minor_loop == MinorLoop::kLag) {
    state.rn.minor_psi = settings_.rn_loop.kv * inputs.rn_in_per_rev;
    state.rot.minor_psi = settings_.rot_loop.kv * inputs.rot_psi;
  }
  // Automatic control is switched on with the integral preloaded to the feed in force; the
  // proportional and minor-loop terms act from the first sample.
  state.rn.integral_psi = state.demand_psi;
  state.rot.integral_psi = state.demand_psi;
  state.pending_psi.assign(static_cast<std::size_t>(settings_.computation_delay_samples),
                           state.demand_psi);
  const AdaptiveSettings& a = settings_.adaptive;
  state.gain.exponent = settings_.schedule.fallback_exponent;
  state.gain.dist_exponent = settings_.schedule.fallback_dist_exponent;
  for (LineEstimate* line : {&state.gain.rate, &state.gain.dist}) {
    line->covariance[0][0] = 1e3;
    line->covariance[1][1] = a.initial_variance;
  }
  state.gain.rate.theta[1] = state.gain.exponent;
  state.gain.dist.theta[1] = state.gain.dist_exponent;
  return state;
}

namespace {

// theta <- theta + k (y - phi' theta), k = P phi / (lambda + phi' P phi),
// P <- (P - k phi' P) / lambda, with phi = (1, x). The first data set the intercept instead.
void UpdateLine(LineEstimate& line, double x, double y, double forgetting) {
  if (!line.started) {
    line.theta[0] = y - line.theta[1] * x;
    line.started = true;
    return;
  }
  const double phi[2] = {1.0, x};
  double p_phi[2];
  for (int i = 0; i < 2; ++i) {
    p_phi[i] = line.covariance[i][0] * phi[0] + line.covariance[i][1] * phi[1];
  }
  const double denominator = forgetting + phi[0] * p_phi[0] + phi[1] * p_phi[1];
  const double residual = y - (line.theta[0] * phi[0] + line.theta[1] * phi[1]);
  for (int i = 0; i < 2; ++i) line.theta[i] += p_phi[i] / denominator * residual;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      line.covariance[i][j] =
          (line.covariance[i][j] - p_phi[i] * p_phi[j] / denominator) / forgetting;
    }
  }
}

}  // namespace

void Controller::UpdateExponents(GainEstimate& gain,
                                 double ln_rn,
                                 double ln_feed,
                                 double dist_psi) const {
  const AdaptiveSettings& a = settings_.adaptive;
  const double previous = gain.lagged_ln_feed;
  gain.lagged_ln_feed = feed_lag_keep_ * gain.lagged_ln_feed + (1.0 - feed_lag_keep_) * ln_feed;
  const bool excited = std::abs(gain.lagged_ln_feed - previous) >= a.excitation_ln_feed;
  if (excited || !gain.rate.started) {
    UpdateLine(gain.rate, gain.lagged_ln_feed, ln_rn, a.forgetting);
    gain.exponent = std::clamp(gain.rate.theta[1], a.min_exponent, a.max_exponent);
  }
  if ((excited || !gain.dist.started) && dist_psi > 0.0) {
    UpdateLine(gain.dist, gain.lagged_ln_feed, std::log(dist_psi), a.forgetting);
    gain.dist_exponent = std::clamp(gain.dist.theta[1], a.min_exponent, a.max_exponent);
  }
}

double Controller::Scale(GainEstimate& gain, const ControllerInputs& inputs) const {
  if (settings_.kind == ControllerKind::kThesis) return 1.0;
  const ScheduleSettings& s = settings_.schedule;
  if (inputs.feed_psi < s.min_feed_psi || !(inputs.rn_in_per_rev > 0.0)) return gain.scale;
  const double ln_rn = std::log(inputs.rn_in_per_rev);
  const double ln_feed = std::log(inputs.feed_psi);
  if (settings_.kind == ControllerKind::kAdaptive) {
    if (!gain.started) gain.lagged_ln_feed = ln_feed;
    UpdateExponents(gain, ln_rn, ln_feed, inputs.dist_psi);
  } else {
    gain.exponent = std::isfinite(inputs.exponent) ? inputs.exponent : s.fallback_exponent;
  }
  // g = x (R/N) / W, the static gain of eq. 5.2 at fixed N, smoothed in logarithm.
  const double ln_gain = std::log(gain.exponent) + ln_rn - ln_feed;
  gain.ln_gain =
      gain.started ? estimate_keep_ * gain.ln_gain + (1.0 - estimate_keep_) * ln_gain : ln_gain;
  gain.started = true;
  gain.scale = std::clamp(s.reference_gain_in_per_rev_per_psi / std::exp(gain.ln_gain), s.min_scale,
                          s.max_scale);
  return gain.scale;
}

double Controller::IntegralStep(const LoopSettings& loop, double error) const {
  return settings_.integral_gain == IntegralGain::kPerSecond ? loop.ki * settings_.period_s * error
                                                             : loop.ki * error;
}

double Controller::MinorOutput(const LoopSettings& loop, LoopState& state, double y) const {
  const double tn = loop.minor_filter_s;
  const double t = settings_.period_s;
  if (settings_.minor_loop == MinorLoop::kDerivative) {
    // Kv s / (1 + Tn s) by the backward difference s = (1 - z^-1) / T:
    // m[k] = (Tn m[k-1] + Kv (y[k] - y[k-1])) / (Tn + T), then limited.
    state.minor_psi = (tn * state.minor_psi + loop.kv * (y - state.previous_output)) / (tn + t);
    state.minor_psi = std::clamp(state.minor_psi, -loop.minor_limit_psi, loop.minor_limit_psi);
  } else {
    // Kv / (1 + Tn s), pole sampled exactly.
    const double keep = std::exp(-t / tn);
    state.minor_psi = keep * state.minor_psi + (1.0 - keep) * loop.kv * y;
  }
  state.previous_output = y;
  return state.minor_psi;
}

double Controller::Update(ControllerState& state, const ControllerInputs& inputs) const {
  const ControllerSettings& s = settings_;
  // Error filters (fig. 7.3), both loops always.
  state.rn.filtered_error =
      rn_error_keep_ * state.rn.filtered_error +
      (1.0 - rn_error_keep_) * (s.rn_preset_in_per_rev - inputs.rn_in_per_rev);
  state.rot.filtered_error = rot_error_keep_ * state.rot.filtered_error +
                             (1.0 - rot_error_keep_) * (s.rot_preset_psi - inputs.rot_psi);
  const double previous_scale = state.gain.scale;
  const double scale = Scale(state.gain, inputs);
  LoopSettings rn_loop = s.rn_loop;
  rn_loop.kp *= scale;
  rn_loop.ki *= scale;
  const double rn_minor = scale * MinorOutput(s.rn_loop, state.rn, inputs.rn_in_per_rev);
  const double rot_minor = MinorOutput(s.rot_loop, state.rot, inputs.rot_psi);

  // Section 8.2: the filtered error is what satisfies the switching condition.
  Mode next = NextMode(state.mode, s.rn_preset_in_per_rev - state.rn.filtered_error,
                       s.rot_preset_psi - state.rot.filtered_error, s);
  // The feed-forward's cap says a softer rock is at hand: R/N is what to regulate there.
  if (std::isfinite(inputs.feed_cap_psi)) next = Mode::kPenetrationPerRev;
  state.switched = next != state.mode;
  state.mode = next;

  const bool rn_active = state.mode == Mode::kPenetrationPerRev;
  const LoopSettings& loop = rn_active ? rn_loop : s.rot_loop;
  LoopState& active = rn_active ? state.rn : state.rot;
  LoopState& idle = rn_active ? state.rot : state.rn;
  const LoopSettings& idle_loop = rn_active ? s.rot_loop : rn_loop;
  const double minor = rn_active ? rn_minor : rot_minor;
  const double idle_minor = rn_active ? rot_minor : rn_minor;

  const double proportional = loop.kp * active.filtered_error;
  if (state.switched) {
    // Integral preload: the new loop starts from the demand in force.
    active.integral_psi = state.demand_psi - proportional + minor;
  } else if (rn_active && scale != previous_scale) {
    // Bumpless gain change: the integral takes up the change of the proportional and
    // minor-loop terms, so the demand moves only by the integral's own step. Not past a
    // limit, though: with the demand held at 0 (R/N far above its preset in a soft rock)
    // and the gain scale falling, taking up the change drove the integral thousands of psi
    // below 0, and the demand stayed at 0 for up to 28 s after R/N fell back (issue 16). The
    // change is conditional like the integral's own step: none of it further past a limit.
    const double change = (previous_scale - scale) / scale * (proportional - minor);
    const double before = proportional + active.integral_psi - minor;
    active.integral_psi += change < 0.0 ? std::max(change, std::min(0.0, s.feed_min_psi - before))
                                        : std::min(change, std::max(0.0, s.feed_max_psi - before));
  }
  const double unsaturated = proportional + active.integral_psi - minor;
  double demand = std::clamp(unsaturated, s.feed_min_psi, s.feed_max_psi);
  const double step = IntegralStep(loop, active.filtered_error);
  const bool winding_up = (unsaturated >= s.feed_max_psi && step > 0.0) ||
                          (unsaturated <= s.feed_min_psi && step < 0.0);
  if (!winding_up) {
    active.integral_psi += step;
    demand = std::clamp(proportional + active.integral_psi - minor, s.feed_min_psi, s.feed_max_psi);
  }
  double cap_psi = inputs.feed_cap_psi;
  if (rn_active && s.kind != ControllerKind::kThesis && s.schedule.rot_override &&
      inputs.feed_psi >= s.schedule.min_feed_psi && inputs.rot_psi > 0.0) {
    const double b = s.kind == ControllerKind::kAdaptive   ? state.gain.dist_exponent
                     : std::isfinite(inputs.dist_exponent) ? inputs.dist_exponent
                                                           : s.schedule.fallback_dist_exponent;
    const double slope = b * inputs.rot_psi / inputs.feed_psi;  // psi of P_rot per psi of W
    cap_psi = std::min(cap_psi, inputs.feed_psi + (s.rot_preset_psi - inputs.rot_psi) / slope);
  }
  if (demand > cap_psi) {
    // The loop is held at the cap (back-calculation), and resumes from it; the integral is
    // held within the feed range. Without that, held at the cap with R/N far below its
    // preset (a rock too hard for the preset: a proportional term of 4900 psi), the
    // integral went 3100 psi below 0, and at the next, softer rock the demand sat at 0 for
    // 4 s after R/N fell below its preset (issue 16's ensemble).
    demand = std::max(cap_psi, s.feed_min_psi);
    active.integral_psi = std::clamp(demand - proportional + minor, s.feed_min_psi, s.feed_max_psi);
  }
  // External reset: the idle loop would hand over this very demand.
  idle.integral_psi = demand - idle_loop.kp * idle.filtered_error + idle_minor;
  state.demand_psi = demand;

  if (state.pending_psi.empty()) return demand;
  const double applied = state.pending_psi.front();
  state.pending_psi.erase(state.pending_psi.begin());
  state.pending_psi.push_back(demand);
  return applied;
}

}  // namespace drillkit::sim

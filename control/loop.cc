#include "control/loop.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "filters/state_space.h"

namespace drillkit::control {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The plant at rest in one rock, the feed demand held at `demand_psi`.
struct SteadyPlant {
  sim::Plant plant;
  double rpm_setpoint;

  sim::PlantState At(double demand_psi) const {
    return plant.Initial(0.0, rpm_setpoint, demand_psi);
  }
  sim::Measurement MeasureAt(double demand_psi) const { return plant.Measure(At(demand_psi)); }
};

// The demand in [low, high] at which `output` (increasing in the demand) reaches `target`.
double Solve(const std::function<double(double)>& output, double target, double low, double high) {
  for (int i = 0; i < 200 && high - low > 1e-10 * high; ++i) {
    const double mid = 0.5 * (low + high);
    (output(mid) < target ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace

const char* OperatingModeName(OperatingMode mode) {
  switch (mode) {
    case OperatingMode::kPenetrationPerRev:
      return "rn";
    case OperatingMode::kRotationPressure:
      return "prot";
    case OperatingMode::kFeedSaturated:
      return "saturated";
    case OperatingMode::kRotOverride:
      return "override";
  }
  return "rn";
}

OperatingPoint FindOperatingPoint(const model::DrillModel& model,
                                  const std::string& rock_id,
                                  double rpm_setpoint,
                                  const sim::ControllerSettings& controller,
                                  const sim::PlantSettings& plant) {
  const SteadyPlant steady{sim::Plant(model, model::Strata({{0.0, 1.0, rock_id}}), plant),
                           rpm_setpoint};
  const double low = std::max(controller.feed_min_psi, plant.min_feed_psi);
  const double high = std::min(controller.feed_max_psi, model.rig.max_feed_psi);
  const auto rn = [&](double w) { return steady.MeasureAt(w).rn_in_per_rev; };
  const auto rot = [&](double w) { return steady.MeasureAt(w).rot_psi; };

  OperatingPoint point;
  point.rock_id = rock_id;
  point.rpm_setpoint = rpm_setpoint;
  const double preset = controller.rn_preset_in_per_rev;
  if (rn(high) >= preset && rn(low) <= preset) {
    point.feed_demand_psi = Solve(rn, preset, low, high);
    point.mode = rot(point.feed_demand_psi) > controller.rot_max_psi
                     ? OperatingMode::kRotationPressure
                     : OperatingMode::kPenetrationPerRev;
  } else {
    point.feed_demand_psi = rn(high) < preset ? high : low;
    point.mode = rot(high) > controller.rot_max_psi && rn(high) < preset
                     ? OperatingMode::kRotationPressure
                     : OperatingMode::kFeedSaturated;
  }
  // The scheduled kinds' override caps the R/N loop before P_rot reaches its maximum.
  const bool override = controller.kind != sim::ControllerKind::kThesis &&
                        controller.schedule.rot_override &&
                        point.mode != OperatingMode::kFeedSaturated &&
                        rot(point.feed_demand_psi) > controller.rot_preset_psi;
  if (override) point.mode = OperatingMode::kRotOverride;
  if (point.mode == OperatingMode::kRotationPressure || override) {
    point.feed_demand_psi = Solve(rot, controller.rot_preset_psi, low, high);
  }

  const sim::PlantState state = steady.At(point.feed_demand_psi);
  point.feed_psi = state.feed_psi;
  point.speed_rpm = state.speed_rpm;
  point.rate_ft_per_hr = state.rate_ft_per_hr;
  point.rot_psi = state.rot_psi;
  point.rn_in_per_rev = steady.plant.Measure(state).rn_in_per_rev;

  // Central differences of the algebraic plant (eqs. 5.2, 5.9, 6.3 solved together).
  const double h = 1e-4 * point.feed_demand_psi;
  const sim::PlantState up = steady.At(point.feed_demand_psi + h);
  const sim::PlantState down = steady.At(point.feed_demand_psi - h);
  const double d_rate = (up.rate_ft_per_hr - down.rate_ft_per_hr) / (2.0 * h);
  const double d_speed = (up.speed_rpm - down.speed_rpm) / (2.0 * h);
  const double d_dist = (up.dist_psi - down.dist_psi) / (2.0 * h);
  if (point.mode == OperatingMode::kRotationPressure || override) {
    point.lagged_per_psi = d_dist;
    point.direct_per_psi = model.rotation_friction.per_rpm_psi * d_speed;
  } else {
    // R/N = R_measured / (5 N): R through the lag, N at once.
    point.lagged_per_psi = d_rate / (5.0 * point.speed_rpm);
    point.direct_per_psi =
        -point.rate_ft_per_hr / (5.0 * point.speed_rpm * point.speed_rpm) * d_speed;
  }
  if (override) {
    // The adaptive kind's estimate of b settles at the plant's.
    const double b =
        controller.kind == sim::ControllerKind::kAdaptive || controller.schedule.rock_known
            ? model.DisturbanceLaw(rock_id).b
            : controller.schedule.fallback_dist_exponent;
    point.override_slope = b * point.rot_psi / point.feed_psi;
  }
  if (controller.kind != sim::ControllerKind::kThesis &&
      point.mode == OperatingMode::kPenetrationPerRev) {
    const sim::ScheduleSettings& s = controller.schedule;
    const double exponent = controller.kind == sim::ControllerKind::kAdaptive || s.rock_known
                                ? model.RockById(rock_id).penetration_rate.x
                                : s.fallback_exponent;
    const double gain = exponent * point.rn_in_per_rev / point.feed_psi;
    point.gain_scale =
        std::clamp(s.reference_gain_in_per_rev_per_psi / gain, s.min_scale, s.max_scale);
  }
  return point;
}

LinearLoop::LinearLoop(const model::DrillModel& model,
                       const OperatingPoint& point,
                       const sim::ControllerSettings& controller,
                       const sim::PlantSettings& plant)
    : open_loop_(point.mode == OperatingMode::kFeedSaturated),
      period_s_(controller.period_s),
      scale_(point.gain_scale),
      computation_delay_(controller.computation_delay_samples) {
  // States [W, lagged W]; y = lagged_per_psi lagged W + direct_per_psi W.
  filters::ContinuousStateSpace system;
  const double tau = model.feed_actuator.tau_s;
  const double lag = plant.measurement_lag_s;
  system.A = Eigen::Matrix2d{{-1.0 / tau, 0.0}, {1.0 / lag, -1.0 / lag}};
  system.B = Eigen::Vector2d{model.feed_actuator.gain / tau, 0.0};
  system.C = Eigen::RowVector2d{point.direct_per_psi, point.lagged_per_psi};
  c_ = system.C;
  // The delay as m whole periods and a fraction: over a period the held input changes at
  // `fraction` into it (modified z-transform).
  const double periods = model.feed_actuator.delay_s / period_s_;
  delay_samples_ = static_cast<int>(std::floor(periods + 1e-9));
  const double fraction_s = std::max(0.0, model.feed_actuator.delay_s - delay_samples_ * period_s_);
  if (fraction_s < 1e-9 * period_s_) {
    const filters::DiscreteStateSpace whole = filters::DiscretizeZeroOrderHold(system, period_s_);
    phi_ = whole.Phi;
    gamma_now_ = whole.Gamma;
    gamma_before_.setZero();
  } else {
    const filters::DiscreteStateSpace rest =
        filters::DiscretizeZeroOrderHold(system, period_s_ - fraction_s);
    const filters::DiscreteStateSpace first = filters::DiscretizeZeroOrderHold(system, fraction_s);
    phi_ = rest.Phi * first.Phi;
    gamma_now_ = rest.Gamma;
    gamma_before_ = rest.Phi * first.Gamma;
  }

  override_ = point.mode == OperatingMode::kRotOverride;
  override_gain_ = override_ ? 1.0 / point.override_slope : 0.0;
  const bool rn = point.mode == OperatingMode::kPenetrationPerRev;
  const sim::LoopSettings& loop = rn ? controller.rn_loop : controller.rot_loop;
  if (!rn) scale_ = 1.0;
  kp_ = loop.kp;
  ki_ = controller.integral_gain == sim::IntegralGain::kPerSecond ? loop.ki * period_s_ : loop.ki;
  error_keep_ =
      std::exp(-2.0 * std::numbers::pi * sim::ErrorFilterHz(loop, controller.kind) * period_s_);
  derivative_ = controller.minor_loop == sim::MinorLoop::kDerivative;
  if (derivative_) {
    minor_keep_ = loop.minor_filter_s / (loop.minor_filter_s + period_s_);
    minor_input_ = loop.kv / (loop.minor_filter_s + period_s_);
  } else {
    minor_keep_ = std::exp(-period_s_ / loop.minor_filter_s);
    minor_input_ = (1.0 - minor_keep_) * loop.kv;
  }
}

std::complex<double> LinearLoop::Controller(std::complex<double> z) const {
  const std::complex<double> back = 1.0 / z;
  if (override_) {
    // v = W - y / slope: the feed-through of W closes an inner loop, 1 / (1 - z^-d W/u).
    const std::complex<double> delay = std::pow(back, computation_delay_);
    return override_gain_ * delay / (1.0 - delay * Plant(z, true));
  }
  const std::complex<double> filter = (1.0 - error_keep_) / (1.0 - error_keep_ * back);
  const std::complex<double> pi = kp_ + ki_ / (1.0 - back);
  // The minor loop acts on y itself, with the sign of the error's.
  const std::complex<double> minor = derivative_
                                         ? minor_input_ * (1.0 - back) / (1.0 - minor_keep_ * back)
                                         : minor_input_ / (1.0 - minor_keep_ * back);
  return scale_ * (pi * filter + minor) * std::pow(back, computation_delay_);
}

std::complex<double> LinearLoop::Plant(std::complex<double> z, bool feed) const {
  const Eigen::Matrix2cd resolvent =
      (z * Eigen::Matrix2cd::Identity() - phi_.cast<std::complex<double>>()).inverse();
  const Eigen::Vector2cd input =
      gamma_now_.cast<std::complex<double>>() + gamma_before_.cast<std::complex<double>>() / z;
  const Eigen::RowVector2cd output =
      feed ? Eigen::RowVector2cd(1.0, 0.0) : Eigen::RowVector2cd(c_.cast<std::complex<double>>());
  return (output * resolvent * input)(0) * std::pow(1.0 / z, delay_samples_);
}

std::complex<double> LinearLoop::Response(double frequency_hz) const {
  const std::complex<double> z = std::polar(1.0, 2.0 * std::numbers::pi * frequency_hz * period_s_);
  return Controller(z) * Plant(z);
}

Eigen::MatrixXd LinearLoop::ClosedLoop() const {
  // State at sample k: [x (2); u[k-1] .. u[k-m-1]; v[k-1] .. v[k-d]; f, I, m, y at k-1],
  // u the applied demand, v the computed one, f the filtered error, I the integral, m the
  // minor loop's output.
  const int m = delay_samples_;
  const int d = computation_delay_;
  const int h0 = 2;
  const int v0 = h0 + m + 1;
  const int f = v0 + d;
  const int integral = f + 1;
  const int minor = f + 2;
  const int y_before = f + 3;
  const int n = y_before + 1;
  const auto unit = [n](int i) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
    row(i) = 1.0;
    return row;
  };
  Eigen::RowVectorXd y = Eigen::RowVectorXd::Zero(n);
  y.head(2) = c_;
  const Eigen::RowVectorXd filtered = error_keep_ * unit(f) - (1.0 - error_keep_) * y;
  const Eigen::RowVectorXd minor_now =
      derivative_
          ? Eigen::RowVectorXd(minor_keep_ * unit(minor) + minor_input_ * (y - unit(y_before)))
          : Eigen::RowVectorXd(minor_keep_ * unit(minor) + minor_input_ * y);
  const Eigen::RowVectorXd integral_now = unit(integral) + ki_ * filtered;
  const Eigen::RowVectorXd computed =
      override_ ? Eigen::RowVectorXd(unit(0) - override_gain_ * y)
                : Eigen::RowVectorXd(scale_ * (kp_ * filtered + integral_now - minor_now));
  const Eigen::RowVectorXd applied = d > 0 ? unit(v0 + d - 1) : computed;
  const Eigen::RowVectorXd input_now = m > 0 ? unit(h0 + m - 1) : applied;
  const Eigen::RowVectorXd input_before = unit(h0 + m);

  Eigen::MatrixXd next = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < 2; ++i) {
    next.row(i) = phi_(i, 0) * unit(0) + phi_(i, 1) * unit(1) + gamma_now_(i) * input_now +
                  gamma_before_(i) * input_before;
  }
  next.row(h0) = applied;
  for (int i = 1; i <= m; ++i) next.row(h0 + i) = unit(h0 + i - 1);
  if (d > 0) {
    next.row(v0) = computed;
    for (int i = 1; i < d; ++i) next.row(v0 + i) = unit(v0 + i - 1);
  }
  // Under the override the R/N loop's states are recomputed from the cap every sample.
  if (!override_) {
    next.row(f) = filtered;
    next.row(integral) = integral_now;
    next.row(minor) = minor_now;
  }
  next.row(y_before) = y;
  return next;
}

Margins LinearLoop::ComputeMargins() const {
  Margins margins;
  if (open_loop_) {
    margins.open_loop = true;
    margins.stable = true;
    margins.gain_margin_db = kInfinity;
    margins.phase_margin_deg = kInfinity;
    margins.delay_margin_s = kInfinity;
    return margins;
  }
  margins.spectral_radius = ClosedLoop().eigenvalues().cwiseAbs().maxCoeff();
  margins.stable = margins.spectral_radius < 1.0;

  // Crossings on a logarithmic grid from 1 mHz to the Nyquist frequency, located by linear
  // interpolation between neighbours.
  constexpr int kPoints = 20000;
  const double nyquist_hz = 0.5 / period_s_;
  const double lowest_hz = 1e-3;
  double gain_margin = kInfinity;
  double phase_margin_deg = kInfinity;
  double previous_hz = lowest_hz;
  std::complex<double> previous = Response(lowest_hz);
  // The phase unwrapped from the lowest frequency, where the integrator holds it near -90
  // degrees, so that a crossover behind the delay reads as the lag it is.
  double previous_phase = std::arg(previous);
  for (int i = 1; i <= kPoints; ++i) {
    const double hz = i == kPoints ? nyquist_hz
                                   : lowest_hz * std::pow(nyquist_hz / lowest_hz,
                                                          static_cast<double>(i) / kPoints);
    const std::complex<double> now = Response(hz);
    double phase = std::arg(now);
    phase +=
        2.0 * std::numbers::pi * std::round((previous_phase - phase) / (2.0 * std::numbers::pi));
    // Phase crossover: the phase passes -180 degrees modulo 360 (or ends there at Nyquist).
    const double before_turns =
        std::floor((previous_phase + std::numbers::pi) / (2.0 * std::numbers::pi));
    const double after_turns = std::floor((phase + std::numbers::pi) / (2.0 * std::numbers::pi));
    if (before_turns != after_turns) {
      const double crossing = (std::max(before_turns, after_turns) * 2.0 - 1.0) * std::numbers::pi;
      const double t = (crossing - previous_phase) / (phase - previous_phase);
      const double magnitude = std::abs(previous) + t * (std::abs(now) - std::abs(previous));
      if (1.0 / magnitude < gain_margin) {
        gain_margin = 1.0 / magnitude;
        margins.phase_crossover_hz = previous_hz + t * (hz - previous_hz);
      }
    }
    const double before = std::abs(previous) - 1.0;
    const double after = std::abs(now) - 1.0;
    if (before * after < 0.0) {
      const double t = before / (before - after);
      const double at_phase = previous_phase + t * (phase - previous_phase);
      const double pm = 180.0 + at_phase * 180.0 / std::numbers::pi;
      if (pm < phase_margin_deg) {
        phase_margin_deg = pm;
        margins.gain_crossover_hz = previous_hz + t * (hz - previous_hz);
      }
    }
    previous = now;
    previous_hz = hz;
    previous_phase = phase;
  }
  margins.gain_margin_db = std::isinf(gain_margin) ? kInfinity : 20.0 * std::log10(gain_margin);
  margins.phase_margin_deg = phase_margin_deg;
  margins.delay_margin_s = std::isinf(phase_margin_deg)
                               ? kInfinity
                               : phase_margin_deg / 360.0 / margins.gain_crossover_hz;
  return margins;
}

std::vector<MarginsCase> MarginsGrid(const model::DrillModel& model,
                                     const std::vector<std::string>& rock_ids,
                                     const std::vector<double>& speeds_rpm,
                                     const sim::ControllerSettings& controller,
                                     const sim::PlantSettings& plant) {
  std::vector<MarginsCase> cases;
  for (const std::string& rock : rock_ids) {
    for (const double rpm : speeds_rpm) {
      MarginsCase c;
      c.point = FindOperatingPoint(model, rock, rpm, controller, plant);
      c.margins = LinearLoop(model, c.point, controller, plant).ComputeMargins();
      cases.push_back(c);
    }
  }
  return cases;
}

}  // namespace drillkit::control

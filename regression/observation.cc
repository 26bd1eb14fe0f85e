#include "regression/observation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace drillkit::regression {

ObservationColumns ColumnsFor(const ObservedQuantities& q) {
  const bool feed = q.w == acquisition::Quantity::kFeedPressure;
  const bool pressure = q.rotation == acquisition::Quantity::kRotationPressure;
  const std::string w_name = feed ? "feed" : "wob", w_unit = feed ? "psi" : "klbf";
  const std::string rotation_name = pressure ? "rot" : "torque";
  const std::string load_unit = pressure ? "psi" : "ft_lbf";
  return {w_name + "_" + w_unit,
          w_name + "_sd_" + w_unit,
          rotation_name + "_" + load_unit,
          rotation_name + "_sd_" + load_unit,
          "dist_" + load_unit,
          "dist_sd_" + load_unit};
}

void ObservationAccumulator::Stat::Add(double v) {
  if (!std::isfinite(v)) return;
  if (n++ == 0) first = v;
  const double d = v - first;
  sum += d, sum2 += d * d;
}

double ObservationAccumulator::Stat::Mean() const {
  return n ? first + sum / n : std::numeric_limits<double>::quiet_NaN();
}

double ObservationAccumulator::Stat::Sd() const {
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : 0.0;
}

void ObservationAccumulator::Add(const ObservationSample& s) {
  if (std::isfinite(s.depth_ft)) {
    low_ft_ = depth_.n ? std::min(low_ft_, s.depth_ft) : s.depth_ft;
    high_ft_ = depth_.n ? std::max(high_ft_, s.depth_ft) : s.depth_ft;
  }
  ++samples_;
  depth_.Add(s.depth_ft);
  w_.Add(s.w), rpm_.Add(s.rpm), rpm_setpoint_.Add(s.rpm_setpoint);
  rotation_.Add(s.rotation);
  load_speed_.Add(s.rotation, s.rpm);
  rate_.Add(s.rate_ft_per_hr), rn_.Add(s.rn_in_per_rev);
  for (int a = 0; a < 3; ++a) squares_[a].Add(s.vibration_g[a] * s.vibration_g[a]);
  air_.Add(s.bailing_air_psi);
}

void ObservationAccumulator::LoadAndSpeed::Add(double load_value, double speed_value) {
  if (!std::isfinite(load_value) || !std::isfinite(speed_value)) return;
  if (n++ == 0) load0 = load_value, speed0 = speed_value;
  const double l = load_value - load0, v = speed_value - speed0;
  load += l, speed += v, load2 += l * l, speed2 += v * v, load_speed += l * v;
}

// With u = l - b v (the deviations' dist less its constant): mean u + load0 - (a + b speed0),
// and u's spread from its sums.
void ObservationAccumulator::LoadAndSpeed::Dist(const model::RotationFriction& friction,
                                                double& mean,
                                                double& sd) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (n == 0) {
    mean = sd = kNaN;
    return;
  }
  const double b = friction.per_rpm_psi;
  const double sum = load - b * speed;
  const double sum2 = load2 - 2.0 * b * load_speed + b * b * speed2;
  mean = sum / n + (load0 - friction.RotPsi(speed0));  // eq 5.9
  sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : 0.0;
}

Observation ObservationAccumulator::Finish(
    const State& state,
    const model::Strata& strata,
    const std::optional<model::RotationFriction>& friction) const {
  return Finish(state, strata, low_ft_, high_ft_, friction);
}

Observation ObservationAccumulator::Finish(
    const State& state,
    const model::Strata& strata,
    double from_ft,
    double to_ft,
    const std::optional<model::RotationFriction>& friction) const {
  Observation o;
  o.state = state;
  o.depth_ft = depth_.Mean();
  o.depth_from_ft = depth_.n ? from_ft : std::numeric_limits<double>::quiet_NaN();
  o.depth_to_ft = depth_.n ? to_ft : std::numeric_limits<double>::quiet_NaN();
  // No rock outside the strata file's column: a fit must not take a deeper rock for the
  // bottom layer.
  const bool inside = o.depth_ft >= strata.top_ft() && o.depth_ft <= strata.bottom_ft();
  o.rock = inside ? strata.LayerAt(o.depth_ft).rock_id : "";
  o.w = w_.Mean(), o.w_sd = w_.Sd();
  o.rpm = rpm_.Mean(), o.rpm_sd = rpm_.Sd();
  o.rpm_setpoint = rpm_setpoint_.Mean();
  o.rotation = rotation_.Mean(), o.rotation_sd = rotation_.Sd();
  o.dist = o.dist_sd = std::numeric_limits<double>::quiet_NaN();
  if (friction) load_speed_.Dist(*friction, o.dist, o.dist_sd);
  o.rate_ft_per_hr = rate_.Mean(), o.rate_sd_ft_per_hr = rate_.Sd();
  o.rn_in_per_rev = rn_.Mean(), o.rn_sd_in_per_rev = rn_.Sd();
  o.vibration_axial_rms_g = std::sqrt(squares_[0].Mean());
  o.vibration_transverse_rms_g = std::sqrt(squares_[1].Mean());
  o.vibration_longitudinal_rms_g = std::sqrt(squares_[2].Mean());
  o.bailing_air_psi = air_.Mean();
  o.samples = samples_;
  o.valid_fraction = samples_ ? static_cast<double>(rate_.n) / samples_ : 0.0;
  return o;
}

}  // namespace drillkit::regression

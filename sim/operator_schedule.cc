#include "sim/operator_schedule.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace drillkit::sim {

OperatorSchedule::OperatorSchedule(double rpm) : OperatorSchedule(rpm, {}) {}

OperatorSchedule::OperatorSchedule(double initial_rpm, std::vector<RpmStep> steps)
    : initial_rpm_(initial_rpm), steps_(std::move(steps)) {
  if (!(initial_rpm_ >= 0.0) || !std::isfinite(initial_rpm_)) {
    throw Error("the rotary speed set-point must be >= 0");
  }
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const RpmStep& step = steps_[i];
    if (step.at_time_s.has_value() == step.at_depth_ft.has_value()) {
      throw Error("rotary speed step " + std::to_string(i) +
                  " needs exactly one of at_time_s and at_depth_ft");
    }
    if (!(step.rpm >= 0.0) || !std::isfinite(step.rpm)) {
      throw Error("rotary speed step " + std::to_string(i) + " must set rpm >= 0");
    }
  }
}

double OperatorSchedule::RpmAt(double time_s, double deepest_ft) const {
  double rpm = initial_rpm_;
  for (const RpmStep& step : steps_) {
    const bool fired = step.at_time_s ? time_s >= *step.at_time_s : deepest_ft >= *step.at_depth_ft;
    if (fired) rpm = step.rpm;
  }
  return rpm;
}

}  // namespace drillkit::sim

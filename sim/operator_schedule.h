#pragma once

#include <optional>
#include <vector>

namespace drillkit::sim {

// The operator's rotary speed set-point (section 7.2.1: the operator keeps the rotary speed,
// the controller the feed): constant, or steps taken when a time or a depth is reached.
struct RpmStep {
  std::optional<double> at_time_s;    // the step applies from this time on, or
  std::optional<double> at_depth_ft;  // from when the bit first reaches this depth
  double rpm = 0.0;                   // >= 0
};

class OperatorSchedule {
 public:
  // A constant set-point.
  explicit OperatorSchedule(double rpm);
  // `initial_rpm` until the first step fires; each step fires once its time or depth is
  // reached, and the last fired step wins. Throws drillkit::Error on a negative rpm or a step
  // with neither or both triggers.
  OperatorSchedule(double initial_rpm, std::vector<RpmStep> steps);

  // The set-point at `time_s` with the bit at `deepest_ft` (the deepest point so far).
  double RpmAt(double time_s, double deepest_ft) const;

  double initial_rpm() const { return initial_rpm_; }
  const std::vector<RpmStep>& steps() const { return steps_; }

 private:
  double initial_rpm_;
  std::vector<RpmStep> steps_;
};

}  // namespace drillkit::sim

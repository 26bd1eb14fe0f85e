#pragma once

#include <cstddef>
#include <vector>

namespace drillkit::identification {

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

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// Steps of `level` (a set-point, or a measured response where none was recorded).
std::vector<Step> FindSteps(const std::vector<double>& level,
                            double rate_hz,
                            const StepSettings& settings);

}  // namespace drillkit::identification

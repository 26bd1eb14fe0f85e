#include "identification/steps.h"

#include <algorithm>
#include <cmath>

#include "core/settings_check.h"

namespace drillkit::identification {

std::vector<Step> FindSteps(const std::vector<double>& level,
                            double rate_hz,
                            const StepSettings& s) {
  s.Validate();
  const std::size_t m = std::max<std::size_t>(1, static_cast<std::size_t>(0.2 * rate_hz));
  const std::size_t n = level.size();
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + level[k];
  const auto mean_to = [&](std::size_t k) {  // mean of the m samples ending at k
    return (prefix[k + 1] - prefix[k + 1 - m]) / static_cast<double>(m);
  };
  struct Plateau {
    std::size_t start, end;
    double level;
  };
  std::vector<Plateau> plateaus;
  std::size_t run = 0;
  const auto close = [&](std::size_t end) {
    if (end > run && static_cast<double>(end - run) >= s.min_hold_s * rate_hz)
      plateaus.push_back({run, end, (prefix[end] - prefix[run]) / static_cast<double>(end - run)});
  };
  bool in_plateau = false;
  for (std::size_t k = 2 * m; k < n; ++k) {
    const bool stable = std::abs(mean_to(k) - mean_to(k - m)) <= s.tolerance;
    if (stable && !in_plateau) run = k - m, in_plateau = true;
    if (!stable && in_plateau) close(k - m), in_plateau = false;
  }
  if (in_plateau) close(n);
  std::vector<Step> steps;
  for (std::size_t i = 1; i < plateaus.size(); ++i) {
    const Plateau& a = plateaus[i - 1];
    const Plateau& b = plateaus[i];
    if (std::abs(b.level - a.level) < s.min_step) continue;
    std::size_t at = a.end > m ? a.end - m : 0;
    while (at < b.start && std::abs(level[at] - a.level) <= 0.1 * s.min_step) ++at;
    const std::size_t before = static_cast<std::size_t>(s.before_s * rate_hz);
    Step step;
    step.at = at;
    step.start = std::max(a.start, at > before ? at - before : 0);
    step.end = std::min(b.end, at + static_cast<std::size_t>(s.max_window_s * rate_hz));
    step.from = a.level;
    step.to = b.level;
    steps.push_back(step);
  }
  return steps;
}

void StepSettings::Validate() const {
  SettingsCheck("step")
      .Positive(min_step, "min_step")
      .Positive(tolerance, "tolerance")
      .Positive(min_hold_s, "min_hold_s")
      .NonNegative(before_s, "before_s")
      .Positive(max_window_s, "max_window_s");
}

}  // namespace drillkit::identification

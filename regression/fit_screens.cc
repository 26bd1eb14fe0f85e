#include "regression/fit_screens.h"

#include <cmath>
#include <optional>

#include "regression/fit_support.h"

namespace drillkit::regression {

std::string RateScreen(const Observation& o, const FitSettings& s) {
  if (o.rpm < s.min_rpm) {
    return "bit not rotating: N " + Number(o.rpm) + " rev/min, below " + Number(s.min_rpm);
  }
  if (o.rate_ft_per_hr < s.min_rate_ft_per_hr) {
    return "not drilling: R " + Number(o.rate_ft_per_hr) + " ft/hr, below " +
           Number(s.min_rate_ft_per_hr);
  }
  if (!(o.w > 0.0) || !(o.rpm > 0.0) || !(o.rate_ft_per_hr > 0.0)) {
    return "not positive: W, N or R (the log fit of eq 5.3 needs all three)";
  }
  const double window_s = o.state.steady_to_s - o.state.steady_from_s;
  // A window of no length is one the table does not know (a user's table has no time).
  if (o.state.stepped != "depth" && std::isfinite(window_s) && window_s > 0.0 &&
      window_s * o.valid_fraction < s.min_valid_s) {
    return "short steady window: " + Number(window_s * o.valid_fraction) + " s valid, below " +
           Number(s.min_valid_s) + " s";
  }
  if (o.valid_fraction < s.min_valid_fraction) {
    return "dead channel span: only " + Percent(o.valid_fraction) + " of its window valid";
  }
  if (s.discard_buried_inserts && std::isfinite(o.rn_in_per_rev) &&
      o.rn_in_per_rev > s.longest_insert_in) {
    return "buried inserts: R/N " + Number(o.rn_in_per_rev) + " in/rev above the longest insert " +
           Number(s.longest_insert_in) + " in (buried inserts, section 5.4)";
  }
  return "";
}

std::string DistScreen(const Observation& o, const FitSettings& s) {
  if (!(o.w > 0.0) || !(o.dist > 0.0)) {
    return std::isnan(o.dist) ? std::string(
                                    "not positive: P_dist unknown (no friction line, "
                                    "or a channel it needs unknown)")
           : !(o.w > 0.0) ? "not positive: W " + Number(o.w)
                          : "not positive: P_dist " + Number(o.dist) +
                                " (the rotation load at or below the friction line)";
  }
  if (o.valid_fraction < s.min_valid_fraction) {
    return "dead channel span: only " + Percent(o.valid_fraction) + " of its window valid";
  }
  if (o.rpm < s.min_rpm) {
    return "bit not rotating: N " + Number(o.rpm) + " rev/min, below " + Number(s.min_rpm);
  }
  return "";
}

std::map<std::size_t, std::string> BitBalling(const ObservationTable& t,
                                              const std::vector<std::size_t>& candidates,
                                              const std::map<std::size_t, std::string>& outliers,
                                              const FitSettings& s) {
  std::map<std::size_t, std::string> out;
  std::optional<std::size_t> last_kept;
  for (const std::size_t j : candidates) {
    if (last_kept) {
      const std::size_t i = *last_kept;
      const Observation& a = t.rows[i];
      const Observation& b = t.rows[j];
      const bool same_test =
          t.logs[i] == t.logs[j] && a.state.test == b.state.test && a.state.test != 0;
      const bool w_rose = b.w > a.w * (1.0 + s.balling_drop);
      const bool rose = w_rose || b.rpm > a.rpm * (1.0 + s.balling_drop);
      if (same_test && rose && b.rate_ft_per_hr < a.rate_ft_per_hr * (1.0 - s.balling_drop)) {
        out[j] = "bit balling: R fell " + Percent(1.0 - b.rate_ft_per_hr / a.rate_ft_per_hr) +
                 " from the state before as " + (w_rose ? "W" : "N") + " rose (section 5.3)";
        continue;
      }
    }
    if (!outliers.count(j)) last_kept = j;
  }
  return out;
}

}  // namespace drillkit::regression

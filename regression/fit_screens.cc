#include "regression/fit_screens.h"

#include <cmath>
#include <iterator>
#include <optional>

#include "core/vector_exp.h"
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
  if (std::isfinite(window_s) && window_s > 0.0 && window_s * o.valid_fraction < s.min_valid_s &&
      o.state.stepped != "depth") {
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

void RockColumns::Add(const ObservationTable& t, std::size_t row, const FitSettings& s) {
  const Observation& o = t.rows[row];
  const std::size_t at = rows.size();
  rows.push_back(row);
  w.push_back(o.w), rpm.push_back(o.rpm), rate.push_back(o.rate_ft_per_hr);
  dist.push_back(o.dist), rn.push_back(o.rn_in_per_rev), test.push_back(o.state.test);
  some_dist = some_dist || std::isfinite(o.dist);
  if (std::string why = RateScreen(o, s); why.empty()) {
    rate_usable.push_back(at);
  } else {
    rate_screened.push_back({row, std::move(why)});
  }
  if (std::string why = DistScreen(o, s); why.empty()) {
    dist_usable.push_back(at);
  } else {
    dist_screened.push_back({row, std::move(why)});
  }
}

void RockColumns::Append(RockColumns&& later) {
  const std::size_t offset = rows.size();
  const auto after = [](auto& to, auto& from) {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  };
  after(rows, later.rows);
  after(w, later.w), after(rpm, later.rpm), after(rate, later.rate), after(dist, later.dist);
  after(rn, later.rn), after(test, later.test);
  after(ln_w, later.ln_w), after(ln_rpm, later.ln_rpm), after(ln_rate, later.ln_rate);
  after(ln_dist, later.ln_dist);
  for (std::size_t& at : later.rate_usable) at += offset;
  for (std::size_t& at : later.dist_usable) at += offset;
  after(rate_usable, later.rate_usable), after(dist_usable, later.dist_usable);
  after(rate_screened, later.rate_screened), after(dist_screened, later.dist_screened);
  some_dist = some_dist || later.some_dist;
}

void RockColumns::Finish() {
  ln_w = w, ln_rpm = rpm, ln_rate = rate, ln_dist = dist;
  for (std::vector<double>* c : {&ln_w, &ln_rpm, &ln_rate, &ln_dist}) LogInPlace(*c);
}

std::map<std::size_t, std::string> BitBalling(const ObservationTable& t,
                                              const RockColumns& c,
                                              const std::vector<std::size_t>& candidates,
                                              const std::map<std::size_t, std::string>& outliers,
                                              const FitSettings& s) {
  std::map<std::size_t, std::string> out;
  std::optional<std::size_t> last_kept;
  for (const std::size_t b : candidates) {
    const std::size_t j = c.rows[b];
    if (last_kept) {
      const std::size_t a = *last_kept, i = c.rows[a];
      const bool w_rose = c.w[b] > c.w[a] * (1.0 + s.balling_drop);
      const bool rose = w_rose || c.rpm[b] > c.rpm[a] * (1.0 + s.balling_drop);
      // The numbers first: most pairs differ there, and the log names need not be compared.
      if (rose && c.rate[b] < c.rate[a] * (1.0 - s.balling_drop) && c.test[a] == c.test[b] &&
          c.test[a] != 0 && t.logs[i] == t.logs[j]) {
        out[j] = "bit balling: R fell " + Percent(1.0 - c.rate[b] / c.rate[a]) +
                 " from the state before as " + (w_rose ? "W" : "N") + " rose (section 5.3)";
        continue;
      }
    }
    if (!outliers.count(j)) last_kept = b;
  }
  return out;
}

}  // namespace drillkit::regression

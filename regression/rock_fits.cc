#include "regression/rock_fits.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/parallel.h"
#include "core/settings_check.h"
#include "core/vector_exp.h"
#include "regression/fit_screens.h"
#include "regression/fit_support.h"
#include "regression/least_squares.h"
#include "regression/log_linear_fit.h"
#include "regression/rate_forms.h"

namespace drillkit::regression {
namespace {

constexpr const char* kNoDist =
    "no observation has P_dist (eq 5.9: the rotation load less a friction line, and no line was "
    "known: no states with the bit turning in air to fit one from)";

// The log design of the positions `at`: ln v = b0 + b1 ln W (+ b2 ln N).
LogLinearDesign LogDesign(const RockColumns& c,
                          const std::vector<std::size_t>& at,
                          bool with_speed,
                          const std::vector<double>& value,
                          const std::vector<double>& ln_value) {
  LogLinearDesign d;
  const auto n = static_cast<Eigen::Index>(at.size());
  d.rows.resize(at.size());
  d.value.resize(at.size());
  d.ln_value.resize(n);
  d.x.resize(n, with_speed ? 3 : 2);
  d.x.col(0).setOnes();
  for (std::size_t k = 0; k < at.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    const std::size_t i = at[k];
    d.rows[k] = c.rows[i];
    d.x(r, 1) = c.ln_w[i];
    if (with_speed) d.x(r, 2) = c.ln_rpm[i];
    d.value[k] = value[i];
    d.ln_value(r) = ln_value[i];
  }
  return d;
}

// Penetration rate, eqs 5.2-5.5, by the log fit. Returns the observations it kept for
// chapter 3's forms in R space, when they are to be fitted (N varies).
std::optional<RateSample> FitRate(const ObservationTable& t,
                                  const RockColumns& c,
                                  const FitSettings& s,
                                  RockFits& out) {
  LawFit& rate = out.rate;
  rate.form = "R = K W^x N^y";
  const std::vector<std::size_t>& usable = c.rate_usable;
  rate.discarded = c.rate_screened;
  std::vector<double> ws(usable.size()), ns(usable.size());
  for (std::size_t k = 0; k < usable.size(); ++k) ws[k] = c.w[usable[k]], ns[k] = c.rpm[usable[k]];
  const bool one_speed = !Varies(ns, 0.02);
  const std::size_t p = one_speed ? 2 : 3;
  if (!TooFew(rate, usable.size(), p) && !Varies(ws, 0.02)) {
    rate.skipped = "every W is the same (" + Number(ws.front(), 4) + "): x cannot be fitted";
  }
  if (!rate.ok()) return std::nullopt;
  const LogLinearDesign design = LogDesign(c, usable, !one_speed, c.rate, c.ln_rate);
  // Bit balling among what the Huber rule kept and what it threw out: a balled state is
  // reported as such, not as a mere outlier.
  const auto balling = [&](std::vector<int>& keep, std::vector<Discarded>& outliers) {
    std::map<std::size_t, std::string> outlier_reason;
    for (const Discarded& o : outliers) outlier_reason[o.row] = o.reason;
    const auto balled = BitBalling(t, c, usable, outlier_reason, s);
    if (balled.empty()) return;
    for (Discarded& o : outliers) {
      if (balled.count(o.row)) o.reason = balled.at(o.row);
    }
    std::vector<int> kept;
    for (const int k : keep) {
      const std::size_t row = design.rows[static_cast<std::size_t>(k)];
      if (balled.count(row)) {
        outliers.push_back({row, balled.at(row)});
      } else {
        kept.push_back(k);
      }
    }
    keep = kept;
  };
  const std::vector<int> keep = FitLogLinear(design,
                                             one_speed ? std::vector<std::string>{"ln_K", "x"}
                                                       : std::vector<std::string>{"ln_K", "x", "y"},
                                             s, rate, balling);
  if (!rate.ok()) return std::nullopt;
  if (one_speed) {
    rate.form = "R = K W^x (one speed)";
    rate.notes.push_back("y not determined: every N is " + Number(ns.front(), 4) +
                         " rev/min; K holds N^y at that speed");
    return std::nullopt;
  }
  RateSample sample;
  for (std::vector<double>* v : {&sample.w, &sample.n, &sample.r, &sample.ln_w, &sample.ln_n})
    v->resize(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const std::size_t i = usable[static_cast<std::size_t>(keep[k])];
    sample.w[k] = c.w[i], sample.n[k] = c.rpm[i], sample.r[k] = c.rate[i];
    sample.ln_w[k] = c.ln_w[i], sample.ln_n[k] = c.ln_rpm[i];
  }
  return sample;
}

// Disturbance pressure P_dist = a W^b (table 5.4), by the log fit with the same rule.
// Returns whether any observation had P_dist at all.
bool FitDisturbance(const RockColumns& c, const FitSettings& s, LawFit& dist) {
  dist.form = "P_dist = a W^b";
  const std::vector<std::size_t>& with_dist = c.dist_usable;
  dist.discarded = c.dist_screened;
  std::vector<double> dist_w(with_dist.size());
  for (std::size_t k = 0; k < with_dist.size(); ++k) dist_w[k] = c.w[with_dist[k]];
  // Say why when no observation has P_dist at all: it is the rotation load less the
  // friction line, and there was none to subtract.
  const bool some_dist = c.some_dist;
  if (!TooFew(dist, with_dist.size(), 2) && !Varies(dist_w, 0.02)) {
    dist.skipped = "every W is the same: b cannot be fitted";
  } else if (!some_dist && !c.rows.empty()) {
    dist.skipped = kNoDist;
  }
  if (dist.ok()) {
    FitLogLinear(LogDesign(c, with_dist, false, c.dist, c.ln_dist), {"ln_a", "b"}, s, dist);
  }
  dist.discarded_fraction = DiscardedFraction(dist, c.rows.size());
  return some_dist;
}

// Warren's torque model P_dist = K1 W + K2 sqrt(R/N) W (eqs 5.7-5.8), on the rows both fits
// above kept.
void FitWarrenTorque(const ObservationTable& t,
                     const RockColumns& c,
                     bool some_dist,
                     RockFits& out) {
  LawFit& warren = out.warren_torque;
  warren.form = "P_dist = [K1 + K2 sqrt(R/N)] W";
  std::vector<std::size_t> both;  // positions in c
  std::vector<bool> dropped(t.rows.size(), false);
  for (const LawFit* f : {&out.rate, &out.disturbance}) {
    for (const Discarded& d : f->discarded) dropped[d.row] = true;
  }
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    if (!dropped[c.rows[k]] && std::isfinite(c.rn[k]) && c.rn[k] >= 0.0) both.push_back(k);
  }
  if (TooFew(warren, both.size(), 2) && !some_dist && !c.rows.empty()) warren.skipped = kNoDist;
  if (!warren.ok()) return;
  Eigen::MatrixXd x(static_cast<Eigen::Index>(both.size()), 2);
  Eigen::VectorXd y(static_cast<Eigen::Index>(both.size()));
  for (std::size_t k = 0; k < both.size(); ++k) {
    const std::size_t i = both[k];
    const auto r = static_cast<Eigen::Index>(k);
    x(r, 0) = c.w[i];
    x(r, 1) = std::sqrt(c.rn[i]) * c.w[i];
    y(r) = c.dist[i];
  }
  const LinearFit f = FitLinear(x, y);
  if (!f.full_rank) {
    warren.skipped = "W and sqrt(R/N) W are proportional: K1 and K2 cannot be told apart";
    return;
  }
  warren.parameters = Estimates({"K1", "K2"}, f.coefficients, f.standard_errors, f.dof);
  warren.observations = f.observations;
  warren.r2 = warren.r2_linear = f.r2;
  warren.aic = Aic(f.residual_sum_of_squares, both.size(), 2);
}

// The rate's log fit and P_dist's side by side; then the rate's R-space forms beside
// Warren's torque model, which takes the rows both log fits kept.
RockFits FitRock(const ObservationTable& t,
                 const std::string& rock,
                 const RockColumns& c,
                 const FitSettings& s,
                 int threads) {
  RockFits out;
  out.rock = rock;
  out.rows = static_cast<int>(c.rows.size());
  std::optional<RateSample> sample;
  bool some_dist = false;
  RunBoth(
      threads, [&] { sample = FitRate(t, c, s, out); },
      [&] { some_dist = FitDisturbance(c, s, out.disturbance); });
  const auto buried = std::count_if(c.rn.begin(), c.rn.end(), [&](double rn) {
    return std::isfinite(rn) && rn > s.longest_insert_in;
  });
  if (buried > 0 && !s.discard_buried_inserts) {
    out.rate.notes.push_back(
        std::to_string(buried) + " observations with R/N above the longest insert " +
        Number(s.longest_insert_in) + " in (buried inserts, section 5.4), kept");
  }
  out.rate.discarded_fraction = DiscardedFraction(out.rate, c.rows.size());
  if (!sample) {
    FitWarrenTorque(t, c, some_dist, out);
    return out;
  }
  // Warren's torque model first, so that the shortest piece (Maurer's) comes last.
  RateFormPieces forms(*sample, *out.PowerLaw());
  ForEachIndex(RateFormPieces::kCount + 1, threads, [&](std::size_t i) {
    i == 0 ? FitWarrenTorque(t, c, some_dist, out) : forms.Fit(i - 1);
  });
  RateForms fitted = forms.Take();
  out.rate_linear = std::move(fitted.power_law);
  out.alternatives = std::move(fitted.alternatives);
  out.best_form = std::move(fitted.best_form);
  return out;
}

}  // namespace

double RateK(const LawFit& rate, bool smearing) {
  const std::optional<Estimate> ln_k = rate.Find("ln_K");
  if (!ln_k) throw std::logic_error("RateK of a fit without ln K: " + rate.form);
  return std::exp(ln_k->value) * (smearing ? rate.smearing : 1.0);
}

std::optional<Estimate> LawFit::Find(const std::string& name) const {
  for (const Estimate& e : parameters) {
    if (e.name == name) return e;
  }
  return std::nullopt;
}

std::optional<PowerLawEstimates> RockFits::PowerLaw() const {
  const auto ln_k = rate.Find("ln_K"), x = rate.Find("x");
  if (!rate.ok() || !ln_k || !x) return std::nullopt;
  return PowerLawEstimates{*ln_k, *x, rate.Find("y")};
}

std::optional<DisturbanceEstimates> RockFits::Disturbance() const {
  const auto ln_a = disturbance.Find("ln_a"), b = disturbance.Find("b");
  if (!disturbance.ok() || !ln_a || !b) return std::nullopt;
  return DisturbanceEstimates{*ln_a, *b};
}

std::optional<WarrenEstimates> RockFits::Warren() const {
  const auto k1 = warren_torque.Find("K1"), k2 = warren_torque.Find("K2");
  if (!warren_torque.ok() || !k1 || !k2) return std::nullopt;
  return WarrenEstimates{*k1, *k2};
}

std::optional<Estimate> SteadyStateFits::DroopK() const {
  return droop.ok() ? droop.Find("k") : std::nullopt;
}

SteadyStateFits FitSteadyState(const ObservationTable& table,
                               const FitSettings& settings,
                               int threads) {
  settings.Validate();
  SteadyStateFits out;
  // One pass over the table: each rock's columns, and the droop of eq 6.3 through the
  // origin, N_setpoint - N = k P_rot, on states with the bit loaded (W > 0) and the rotary
  // set-point recorded.
  LawFit& droop = out.droop;
  droop.form = "N = N_no_load - k P_rot";
  const bool rotation_pressure =
      table.quantities.rotation == acquisition::Quantity::kRotationPressure;
  // The table in as many spans as threads, each gathered and its logs taken apart, then
  // joined in table order: the columns are the same on any number (a value's vector log does
  // not depend on its neighbours).
  struct Span {
    std::map<std::string, RockColumns> by_rock;
    std::vector<double> d, load;
  };
  const std::size_t spans = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)),
                                                    1, std::max<std::size_t>(table.rows.size(), 1));
  std::vector<Span> gathered(spans);
  ForEachIndex(spans, threads, [&](std::size_t k) {
    Span& span = gathered[k];
    RockColumns* last = nullptr;  // the previous row's rock: rows come in runs
    const std::string* last_rock = nullptr;
    const std::size_t end = table.rows.size() * (k + 1) / spans;
    for (std::size_t i = table.rows.size() * k / spans; i < end; ++i) {
      const Observation& o = table.rows[i];
      if (!o.rock.empty()) {
        if (last == nullptr || o.rock != *last_rock) {
          last = &span.by_rock[o.rock], last_rock = &o.rock;
        }
        last->Add(table, i, settings);
      }
      if (!rotation_pressure || !std::isfinite(o.rpm_setpoint) || !std::isfinite(o.rpm) ||
          !std::isfinite(o.rotation) || !(o.w > 0.0) || o.rpm_setpoint <= 0.0) {
        continue;
      }
      span.d.push_back(o.rpm_setpoint - o.rpm);
      span.load.push_back(o.rotation);
    }
    for (auto& [rock, columns] : span.by_rock) columns.Finish();
  });
  std::map<std::string, RockColumns>& by_rock = gathered.front().by_rock;
  std::vector<double>& d = gathered.front().d;
  std::vector<double>& load = gathered.front().load;
  for (std::size_t k = 1; k < spans; ++k) {
    for (auto& [rock, columns] : gathered[k].by_rock) by_rock[rock].Append(std::move(columns));
    d.insert(d.end(), gathered[k].d.begin(), gathered[k].d.end());
    load.insert(load.end(), gathered[k].load.begin(), gathered[k].load.end());
  }
  double pp = 0.0, dp = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) pp += load[i] * load[i], dp += d[i] * load[i];
  // The rocks side by side; a rock alone (or one of fewer than the threads) has the threads
  // to itself.
  std::vector<std::pair<const std::string*, RockColumns*>> rocks;
  for (auto& [rock, columns] : by_rock) rocks.emplace_back(&rock, &columns);
  out.rocks.resize(rocks.size());
  const int per_rock = std::max(1, threads / std::max(1, static_cast<int>(rocks.size())));
  ForEachIndex(rocks.size(), threads, [&](std::size_t i) {
    out.rocks[i] = FitRock(table, *rocks[i].first, *rocks[i].second, settings, per_rock);
  });
  if (!TooFew(droop, d.size(), 1)) {
    const double k = dp / pp;
    double rss = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) rss += std::pow(d[i] - k * load[i], 2);
    const double se = std::sqrt(rss / static_cast<double>(d.size() - 1) / pp);
    droop.parameters = Estimates({"k"}, Eigen::VectorXd::Constant(1, k),
                                 Eigen::VectorXd::Constant(1, se), static_cast<int>(d.size()) - 1);
    droop.observations = static_cast<int>(d.size());
    droop.r2 = droop.r2_linear = R2(rss, d);
  }
  return out;
}

void FitSettings::Validate() const {
  SettingsCheck("fit")
      .Within(min_valid_fraction, 0.0, 1.0, "min_valid_fraction")
      .NonNegative(min_rpm, "min_rpm")
      .NonNegative(min_rate_ft_per_hr, "min_rate_ft_per_hr")
      .NonNegative(min_valid_s, "min_valid_s")
      .Within(balling_drop, 0.0, 1.0, "balling_drop")
      .Positive(longest_insert_in, "longest_insert_in")
      .Positive(huber_k, "huber_k")
      .That(outlier_sigma > 0.0, "outlier_sigma", "a positive number (infinity: no outlier rule)")
      .Positive(min_scale, "min_scale")
      .That(max_cooks_distance > 0.0, "max_cooks_distance",
            "a positive number (infinity: no influence screen)");
}

}  // namespace drillkit::regression

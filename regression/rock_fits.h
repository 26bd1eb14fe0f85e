#pragma once

#include <optional>
#include <string>
#include <vector>

#include "acquisition/depth.h"
#include "fitting/estimate.h"
#include "regression/friction.h"
#include "regression/observation_table.h"

namespace drillkit::regression {

// How the steady-state fits of chapter 5 treat their observations.
struct FitSettings {
  // The thesis discarded 13-37 % of its observations by hand (table 5.1); drillkit does it by
  // rule. An observation with less of its window valid than this has a dead channel span in
  // it. A state whose R falls below the state before it in the same test while W or N rose
  // is bit balling, which the thesis left out of its fits (5.3). R/N above the longest
  // insert buries the inserts (section 5.4): the thesis's own laws predict it above 1200 psi
  // in three rocks (table 5.2), so it is reported, and discarded only when asked.
  double min_valid_fraction = 0.9;
  // Physical screens, before any fit, each its own reason: the bit not rotating (N below
  // min_rpm: the feed test of table 4.1 B1, whose N of a few hundredths of a rev/min would
  // otherwise sit at ln N = -4 and decide y), not drilling (R below min_rate_ft_per_hr), and
  // a state whose steady window held fewer valid seconds than min_valid_s (depth intervals
  // have no time and are not screened by it).
  double min_rpm = acquisition::kMinDrillingRpm;
  double min_rate_ft_per_hr = 0.5;
  double min_valid_s = 10.0;
  double balling_drop = 0.05;  // R down by more than 5 % where W or N went up by more than 5 %
  double longest_insert_in = 0.5;
  bool discard_buried_inserts = false;
  // Then a Huber fit (IRLS, k = 1.345 robust sigmas, the scale the residuals' MAD x 1.4826)
  // and every observation more than outlier_sigma robust sigmas from it is discarded.
  double huber_k = 1.345;
  double outlier_sigma = 3.0;
  // Floor of the robust sigma in ln R: 2 %, about the resolution of a 30 s state's R (the
  // depth is quantised to 0.02 ft); a state within 6 % of the fit is never an outlier, however
  // tightly the others agree.
  double min_scale = 0.02;
  // Last, influence: an observation whose Cook's distance on the fit of the rest exceeds
  // max_cooks_distance is discarded (one at a time, the largest first), so no single state
  // decides a law. D_i = e_i^2 h_i / (p s^2 (1 - h_i)^2), s^2 = RSS / (n - p) floored at
  // min_scale^2 so that an exact fit's well-placed points are kept. 1 is Cook's own bound.
  double max_cooks_distance = 1.0;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

using fitting::Estimate;

struct Discarded {
  std::size_t row = 0;  // in the observation table
  std::string reason;   // "KIND: details", e.g. "bit not rotating: N 0.02 rev/min, below 5"

  // The reason's kind, the part before its colon: what the tables count by.
  std::string Kind() const { return reason.substr(0, reason.find(':')); }
};

// One law fitted to one rock's observations, or why not.
struct LawFit {
  std::string form;     // e.g. "R = K W^x N^y"
  std::string skipped;  // empty when fitted
  std::vector<Estimate> parameters;
  double r2 = 0.0;           // eq 5.5 in the space fitted (ln R for the log-linear fits)
  double r2_linear = 0.0;    // 1 - RSS / TSS of the law itself (R, P_dist)
  double aic = 0.0;          // n ln(RSS / n) + 2 p, RSS of the law itself
  double residual_sd = 0.0;  // sqrt(RSS / (n - p)) in the space fitted (ln R for the log fits)
  double smearing = 1.0;     // log fits: Duan's factor mean(exp(residual)), E[R] = smearing K ...
  double max_leverage =
      0.0;               // log fits: the largest hat value h_i of the rows used (p / n on average)
  int observations = 0;  // used
  std::vector<Discarded> discarded;
  double discarded_fraction = 0.0;
  std::vector<std::string> notes;  // e.g. "y not determined: every N is 100 rev/min"

  bool ok() const { return skipped.empty(); }
  // The estimate named `name`, if the fit has it (the typed accessors below are the code's
  // way in; this serves them and the Python module).
  std::optional<Estimate> Find(const std::string& name) const;
};

// The laws' estimates as code names them, so that a misspelt parameter is a compile error.
struct PowerLawEstimates {  // ln R = ln K + x ln W + y ln N (eqs 5.2-5.3)
  Estimate ln_k, x;
  std::optional<Estimate> y;  // absent when every N was the same (K holds N^y)
};
struct DisturbanceEstimates {  // ln P_dist = ln a + b ln W (table 5.4)
  Estimate ln_a, b;
};
struct WarrenEstimates {  // P_dist = [K1 + K2 sqrt(R/N)] W (eqs 5.7-5.8)
  Estimate k1, k2;
};

struct RockFits {
  std::string rock;
  int rows = 0;        // observations of the rock in the table
  LawFit rate;         // eqs 5.2-5.5: ln R = ln K + x ln W + y ln N by QR (the model's)
  LawFit rate_linear;  // the same law fitted in R space, from the log estimates
  std::vector<LawFit> alternatives;  // chapter 3's forms, fitted in R space
  std::string best_form;  // lowest AIC among the power law (R space) and the alternatives
  LawFit disturbance;     // P_dist = a W^b (table 5.4)
  LawFit warren_torque;   // P_dist = [K1 + K2 sqrt(R/N)] W (eqs 5.7-5.8, table 5.3)

  // Each law's estimates where it was fitted, none where it was skipped.
  std::optional<PowerLawEstimates> PowerLaw() const;
  std::optional<DisturbanceEstimates> Disturbance() const;
  std::optional<WarrenEstimates> Warren() const;
};

struct SteadyStateFits {
  std::vector<RockFits> rocks;
  LawFit droop;  // N = N_no_load - k P_rot (eq 6.3), from states with the rotary set-point

  // k of eq 6.3 (rev/min per psi) where the droop was fitted.
  std::optional<Estimate> DroopK() const;
};

// K of eq 5.2 from the rate fit's ln K; times Duan's smearing factor when `smearing`, so
// that the law gives the mean R rather than the median.
double RateK(const LawFit& rate, bool smearing);

// Fits every rock of the table (rows with an empty rock are left out). A fit that cannot be
// made says why in `skipped`: too few observations (fewer than parameters + 2), W, N or R
// not positive for a log fit, every W equal. On `threads` threads: the rocks side by side,
// or one rock's independent fits (its rate and P_dist, then its R-space forms); the fits
// are the same on any number.
SteadyStateFits FitSteadyState(const ObservationTable& table,
                               const FitSettings& settings = {},
                               int threads = 1);

}  // namespace drillkit::regression

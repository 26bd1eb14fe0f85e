#pragma once

#include <string>
#include <vector>

#include "regression/rate_law_kernels.h"
#include "regression/rock_fits.h"

namespace drillkit::regression {

// Chapter 3's penetration-rate forms fitted in R space to the observations the log fit kept
// (the log fit's y determined): the power law of eq 5.2 again (from
// the log fit's estimates), Maurer's R = k W^2 N (eq 3.17, linear in k), Cunningham's R = c W^x N
// (eq 3.19) and Warren's R = (a / (N^b W^2) + c / N)^-1 (eq 3.21), with the lowest AIC's form
// named.
struct RateForms {
  LawFit power_law;
  std::vector<LawFit> alternatives;  // Maurer, Cunningham, Warren
  std::string best_form;
};
// The observations given to them, alike indexed: W, N and R, with ln W and ln N.
struct RateSample {
  std::vector<double> w, n, r, ln_w, ln_n;
};
// On `threads` threads, the forms side by side (RateFormPieces).
RateForms FitRateForms(const RateSample& sample, const PowerLawEstimates& log_fit, int threads = 1);

// The forms as pieces of work, for a caller that runs them beside work of its own: each
// piece once, any two at the same time on different threads, then Take. The sample must
// outlive the pieces.
class RateFormPieces {
 public:
  RateFormPieces(const RateSample& sample, const PowerLawEstimates& log_fit);
  // Warren's form, Cunningham's, the power law and Maurer's: the longest first.
  static constexpr std::size_t kCount = 4;
  void Fit(std::size_t piece);
  // The forms, once every piece is fitted.
  RateForms Take();

 private:
  const RateSample& sample_;
  PowerLawEstimates log_fit_;
  RateColumns columns_;  // the sample's R, ln W and ln N
  double total_;
  LawFit warren_, cunningham_, power_law_, maurer_;
};

}  // namespace drillkit::regression

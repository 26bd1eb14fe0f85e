#pragma once

#include <string>

namespace drillkit::fitting {

// One fitted parameter with its standard error and 95 % interval, value +- t se with t the
// Student quantile on the fit's residual degrees of freedom: the one shape of an estimate
// for the steady-state laws (regression/) and the actuators (identification/).
struct Estimate {
  std::string name;
  double value = 0.0;
  double se = 0.0;
  double low95 = 0.0;
  double high95 = 0.0;
};

// The estimate with its interval from `dof` residual degrees of freedom (NaN bounds below 1;
// a standard error of 0, a value held rather than fitted, gives the value itself).
Estimate MakeEstimate(std::string name, double value, double se, int dof);

// The two-sided 95 % Student t quantile for `dof` degrees of freedom (dof >= 1), for
// confidence intervals coefficient +- t se; NaN below 1.
double StudentT95(int dof);

}  // namespace drillkit::fitting

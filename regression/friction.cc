#include "regression/friction.h"

#include <cmath>

#include "core/error.h"
#include "regression/least_squares.h"

namespace drillkit::regression {

FrictionFit FitFrictionLine(const std::vector<Observation>& in_air) {
  std::vector<const Observation*> usable;
  for (const Observation& o : in_air) {
    if (std::isfinite(o.rpm) && std::isfinite(o.rotation)) usable.push_back(&o);
  }
  if (usable.size() < 3) {
    throw NoResultError("the friction line needs at least 3 states with the bit turning in air; " +
                        std::to_string(usable.size()) + " found");
  }
  Eigen::MatrixXd x(usable.size(), 2);
  Eigen::VectorXd y(usable.size());
  for (std::size_t i = 0; i < usable.size(); ++i) {
    x(static_cast<long>(i), 0) = 1.0;
    x(static_cast<long>(i), 1) = usable[i]->rpm;
    y(static_cast<long>(i)) = usable[i]->rotation;
  }
  const LinearFit fit = FitLinear(x, y);
  if (!fit.full_rank) {
    throw NoResultError("the friction line needs states in air at two or more speeds");
  }
  FrictionFit out;
  out.line.offset_psi = fit.coefficients(0);
  out.line.per_rpm_psi = fit.coefficients(1);
  out.line.fit.r2 = fit.r2;
  out.line.fit.observations = fit.observations;
  out.line.fit.discarded_fraction = 0.0;
  out.offset_se_psi = fit.standard_errors(0);
  out.per_rpm_se_psi = fit.standard_errors(1);
  return out;
}

}  // namespace drillkit::regression

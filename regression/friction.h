#pragma once

#include <string>
#include <vector>

#include "model/drill_model.h"
#include "regression/segmentation.h"

namespace drillkit::regression {

// The friction line P_rot = c0 + c1 N (eqs 4.18, 5.9) fitted by least squares to states
// with the bit turning in air.
struct FrictionFit {
  model::RotationFriction line;  // with r2 and the observations used
  double offset_se_psi = 0.0;
  double per_rpm_se_psi = 0.0;
};

// Needs at least 3 states (parameters + 1, so that the residual variance is known) at two
// or more distinct speeds; throws drillkit::NoResultError saying which is lacking.
FrictionFit FitFrictionLine(const std::vector<Observation>& in_air);

}  // namespace drillkit::regression

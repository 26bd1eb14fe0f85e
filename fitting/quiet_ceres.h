#pragma once

#include <ceres/ceres.h>

namespace drillkit::fitting {

// Ceres reports through glog; drillkit reports a fit's troubles in the fit itself and keeps
// stderr for its one-line errors, so glog is silenced below FATAL (once; any later call does
// nothing). Call it before building a ceres::Problem.
void SilenceCeres();

// How every nonlinear fit of drillkit runs Ceres (regression/ and identification/): dense
// QR, at most 200 iterations, nothing printed (SilenceCeres included).
ceres::Solver::Options QuietSolverOptions();

// Covariance by dense SVD: a few parameters over a few thousand residuals, for which it is
// far cheaper than the default sparse QR, and it reports a rank-deficient Jacobian rather
// than failing.
ceres::Covariance::Options DenseCovariance();

}  // namespace drillkit::fitting

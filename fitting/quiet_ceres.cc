#include "fitting/quiet_ceres.h"

#include <glog/logging.h>

namespace drillkit::fitting {

void SilenceCeres() {
  static const bool quiet = [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    return true;
  }();
  (void)quiet;
}

ceres::Solver::Options QuietSolverOptions() {
  SilenceCeres();
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.logging_type = ceres::SILENT;
  return options;
}

ceres::Covariance::Options DenseCovariance() {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  return options;
}

}  // namespace drillkit::fitting

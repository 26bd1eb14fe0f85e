find_package(Ceres REQUIRED)

drillkit_add_library(identification
  SOURCES dynamics_series.cc steps.cc actuator_fit.cc
  DEPENDS drillkit::acquisition drillkit::filters drillkit::model drillkit::fitting Ceres::ceres)

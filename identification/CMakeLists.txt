find_package(Ceres REQUIRED)

drillkit_add_library(identification
  SOURCES dynamics.cc
  DEPENDS drillkit::acquisition drillkit::filters drillkit::model drillkit::fitting Ceres::ceres)

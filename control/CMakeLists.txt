drillkit_add_library(control
  SOURCES loop.cc
  DEPENDS drillkit::sim drillkit::model drillkit::filters Eigen3::Eigen)

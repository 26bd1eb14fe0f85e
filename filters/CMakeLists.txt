drillkit_add_library(filters
  SOURCES state_space.cc delay.cc
  DEPENDS drillkit::core Eigen3::Eigen)

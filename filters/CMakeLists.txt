drillkit_add_library(filters
  SOURCES state_space.cc delay.cc iir.cc fir.cc response.cc zero_phase.cc decimator.cc
  DEPENDS drillkit::core Eigen3::Eigen)

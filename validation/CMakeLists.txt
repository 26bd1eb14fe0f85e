drillkit_add_library(validation
  SOURCES replay.cc
  DEPENDS drillkit::regression drillkit::sim)

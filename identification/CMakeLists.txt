drillkit_add_library(identification
  SOURCES dynamics_series.cc steps.cc delayed_lag.cc actuator_fit.cc
  DEPENDS drillkit::acquisition drillkit::filters drillkit::model drillkit::fitting)

drillkit_add_library(pipeline
  SOURCES observe_logs.cc actuators.cc fitted_model.cc
  DEPENDS drillkit::regression drillkit::identification drillkit::model drillkit::acquisition)

drillkit_add_library(pipeline
  SOURCES observe_logs.cc actuators.cc fitted_model.cc validate.cc
  DEPENDS drillkit::regression drillkit::identification drillkit::validation drillkit::model
    drillkit::acquisition)

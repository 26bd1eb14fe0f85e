drillkit_add_library(pipeline
  SOURCES observe_logs.cc actuators.cc fitted_model.cc validate.cc synth_recording.cc spectra.cc
    inspect.cc report_data.cc recognize.cc batch_manifest.cc track_fleet.cc
  DEPENDS drillkit::regression drillkit::identification drillkit::validation drillkit::sim drillkit::model
    drillkit::acquisition)

drillkit_add_test(pipeline_test
  SOURCES observe_logs_test.cc fitted_model_test.cc settings_test.cc validate_test.cc
    recording_stages_test.cc report_data_test.cc recognize_test.cc
  DEPENDS drillkit::pipeline drillkit::control drillkit::sim)

drillkit_add_test(control_test
  SOURCES ensemble_test.cc loop_test.cc tune_test.cc online_recognition_test.cc
  DEPENDS drillkit::control)

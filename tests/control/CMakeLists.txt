drillkit_add_test(control_test
  SOURCES loop_test.cc tune_test.cc
  DEPENDS drillkit::control)

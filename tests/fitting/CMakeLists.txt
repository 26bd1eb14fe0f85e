drillkit_add_test(fitting_test
  SOURCES levenberg_marquardt_test.cc
  DEPENDS drillkit::fitting)

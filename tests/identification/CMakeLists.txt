drillkit_add_test(identification_test
  SOURCES dynamics_test.cc delayed_lag_test.cc
  DEPENDS drillkit::identification)

drillkit_add_test(validation_test
  SOURCES replay_test.cc
  DEPENDS drillkit::validation drillkit::model)

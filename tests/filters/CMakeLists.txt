drillkit_add_test(filters_test
  SOURCES state_space_test.cc
  DEPENDS drillkit::filters)

drillkit_add_test(store_test
  SOURCES fleet_store_test.cc
  DEPENDS drillkit::store)

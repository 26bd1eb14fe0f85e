drillkit_add_test(sim_test
  SOURCES actuator_test.cc plant_test.cc controller_test.cc chapter8_test.cc scenario_file_test.cc
    scheduling_test.cc
  DEPENDS drillkit::sim)

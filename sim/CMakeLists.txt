drillkit_add_library(sim
  SOURCES actuator.cc plant.cc controller.cc operator_schedule.cc simulation.cc scenario_file.cc run_summary.cc protocol.cc synth.cc feed_forward.cc random_strata.cc online_recognition.cc
  DEPENDS drillkit::model drillkit::filters)

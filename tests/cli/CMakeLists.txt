drillkit_add_test(cli_test
  SOURCES model_commands_test.cc simulate_command_test.cc inspect_command_test.cc
    spectrum_command_test.cc fit_command_test.cc validate_command_test.cc
    batch_command_test.cc report_command_test.cc control_commands_test.cc reliability_test.cc
    interruption_test.cc batch_resume_test.cc map_command_test.cc step_worker_test.cc
    recognize_command_test.cc track_command_test.cc fleet_store_test.cc
  DEPENDS drillkit::core drillkit::acquisition drillkit::model drillkit::regression drillkit::sim
    drillkit::store drillkit_cli_commands)

drillkit_add_test(cli_test
  SOURCES model_commands_test.cc
  DEPENDS drillkit::core)

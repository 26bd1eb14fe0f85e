add_library(drillkit_cli_commands STATIC table.cc plot.cc model_commands.cc simulate_command.cc synth_command.cc
            synth_recording.cc inspect_command.cc map_command.cc filter_info_command.cc
            derive_command.cc observe_command.cc observe_logs.cc spectrum_command.cc
            fit_command.cc validate_command.cc batch_command.cc report_command.cc
            margins_command.cc tune_command.cc)
target_link_libraries(drillkit_cli_commands PUBLIC drillkit::model drillkit::sim drillkit::acquisition drillkit::filters drillkit::regression drillkit::identification drillkit::validation drillkit::control CLI11::CLI11)
target_include_directories(drillkit_cli_commands PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(drillkit main.cc)
target_link_libraries(drillkit PRIVATE drillkit_cli_commands)
install(TARGETS drillkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

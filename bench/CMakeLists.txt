# Benchmarks: separate executables, never run by the tests. Each prints its figures.
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE drillkit::sim Threads::Threads)
target_compile_definitions(sim_bench PRIVATE DRILLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(ingest_bench ingest_bench.cc)
target_link_libraries(ingest_bench PRIVATE drillkit_cli_commands Threads::Threads)
target_compile_definitions(ingest_bench PRIVATE DRILLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(filters_bench filters_bench.cc)
target_link_libraries(filters_bench PRIVATE drillkit_cli_commands Threads::Threads)
target_compile_definitions(filters_bench PRIVATE DRILLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fit_bench fit_bench.cc)
target_link_libraries(fit_bench PRIVATE drillkit::regression drillkit::identification)
target_compile_definitions(fit_bench PRIVATE DRILLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DRILLKIT_BINARY="$<TARGET_FILE:drillkit>")
add_dependencies(fit_bench drillkit)

add_executable(batch_bench batch_bench.cc)
target_link_libraries(batch_bench PRIVATE drillkit_cli_commands)
target_compile_definitions(batch_bench PRIVATE DRILLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               DRILLKIT_BINARY="$<TARGET_FILE:drillkit>")
add_dependencies(batch_bench drillkit)

add_executable(tune_bench tune_bench.cc)
target_link_libraries(tune_bench PRIVATE drillkit::control)
target_compile_definitions(tune_bench PRIVATE DRILLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(recognize_bench recognize_bench.cc)
target_link_libraries(recognize_bench PRIVATE drillkit::pipeline)
target_compile_definitions(recognize_bench PRIVATE DRILLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

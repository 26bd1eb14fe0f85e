find_package(GTest REQUIRED)
include(GoogleTest)

add_library(drillkit_test_support STATIC test_support.cc)
target_include_directories(drillkit_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(drillkit_test_support PUBLIC
  DRILLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DRILLKIT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  DRILLKIT_BINARY="$<TARGET_FILE:drillkit>")
if(DRILLKIT_SANITIZE)
  target_compile_definitions(drillkit_test_support PUBLIC DRILLKIT_TEST_SANITIZED)
endif()

# drillkit_add_test(NAME SOURCES ... DEPENDS ...): one gtest executable per module.
function(drillkit_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} drillkit_test_support
                                        GTest::gtest_main GTest::gmock)
  add_dependencies(${name} drillkit)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(filters)
add_subdirectory(acquisition)
add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(control)
add_subdirectory(fitting)
add_subdirectory(regression)
add_subdirectory(identification)
add_subdirectory(validation)
add_subdirectory(pipeline)
add_subdirectory(store)
add_subdirectory(cli)

# `cmake --install` gives a package another project can find_package() and link; the fits are
# held to NumPy on the same numbers and to logs a NumPy/SciPy program made (Debian's
# python3-numpy and python3-scipy, for /usr/bin/python3). Release only: the sanitizers would
# check the same code paths again at ten times the cost.
# docs/architecture.md's module graph against the CMake files, and every library's includes
# against the graph.
add_test(NAME layering.IncludesFollowTheModuleGraph
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_module_graph.py
                 ${PROJECT_SOURCE_DIR})
if(NOT DRILLKIT_SANITIZE)
  add_test(NAME numpy.VolveRateLawEqualsLstsq
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/numpy/volve_rate_law_lstsq.py
                   $<TARGET_FILE:drillkit> ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared)
  add_test(NAME fixtures.IndependentLogsFitToTheirTruthFor20Seeds
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/check_independent_fits.py
                   $<TARGET_FILE:drillkit> ${PROJECT_SOURCE_DIR})
  add_test(NAME cluster.SlurmJobArrayEqualsOneMachineBatch
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_fleet_test.sh $<TARGET_FILE:drillkit>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cluster.SlurmJobArrayEqualsOneMachineBatch PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME install.FindPackageConsumer
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
endif()

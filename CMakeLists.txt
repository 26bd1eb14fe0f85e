cmake_minimum_required(VERSION 3.25)
project(drillkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DRILLKIT_BUILD_TESTS "Build the unit tests" ON)
option(DRILLKIT_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(DRILLKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRILLKIT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
option(DRILLKIT_BUILD_PYTHON "Build the drillkit Python module (pybind11; not with sanitizers)" ON)
if(DRILLKIT_SANITIZE OR DRILLKIT_FUZZ)
  set(DRILLKIT_BUILD_PYTHON OFF)
endif()
if(DRILLKIT_BUILD_PYTHON)
  # The module links the static libraries into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # Debian's interpreter, which has python3-numpy and python3-pandas (not a pyenv one).
  if(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the drillkit module")
  endif()
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Werror)
# GCC 12's -Wrestrict misfires inside libstdc++'s std::string operator+ at -O2 (GCC bug
# 105651, fixed in GCC 13); it reports libstdc++, not our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(DRILLKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DRILLKIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DRILLKIT_FUZZ needs clang (libFuzzer)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)

configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h @ONLY)

# drillkit_add_library(NAME SOURCES ... [DEPENDS ...]): one library per source folder,
# exported as drillkit::NAME, headers included as "NAME/header.h".
function(drillkit_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(drillkit_${name} ${ARG_SOURCES})
  add_library(drillkit::${name} ALIAS drillkit_${name})
  set_target_properties(drillkit_${name} PROPERTIES EXPORT_NAME ${name}
                                                   OUTPUT_NAME drillkit_${name})
  target_include_directories(drillkit_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/drillkit>)
  target_link_libraries(drillkit_${name} PUBLIC ${ARG_DEPENDS})
  install(TARGETS drillkit_${name} EXPORT drillkitTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/drillkit/${name}
          FILES_MATCHING PATTERN "*.h")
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
if(DRILLKIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/drillkit/core)

include(CMakePackageConfigHelpers)
install(EXPORT drillkitTargets NAMESPACE drillkit::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drillkit)
configure_package_config_file(cmake/drillkitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/drillkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drillkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/drillkitConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/drillkitConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/drillkitConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drillkit)

# One sanitized clang tree builds both the tests and the fuzz targets (scripts/test.sh).
if(DRILLKIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(DRILLKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DRILLKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

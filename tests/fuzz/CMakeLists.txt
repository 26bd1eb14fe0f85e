# libFuzzer targets for the readers of files users hand us and for the simulator (clang only;
# DRILLKIT_FUZZ=ON). scripts/test.sh builds them in build-fuzz/ and runs each for a bounded
# time on the corpus in corpus/<target>/.
foreach(target channel_map strata model text_export las diggs survey scenario protocol observations
               simulate)
  add_executable(${target}_fuzz ${target}_fuzz.cc)
  target_link_libraries(${target}_fuzz PRIVATE drillkit::acquisition drillkit::model drillkit::sim
                                               drillkit::regression)
  target_include_directories(${target}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()

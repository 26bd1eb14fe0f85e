drillkit_add_test(core_test
  SOURCES json_reader_test.cc atomic_file_test.cc sha256_test.cc csv_test.cc output_set_test.cc
    suggest_test.cc units_test.cc sums_test.cc vector_exp_test.cc parallel_test.cc
  DEPENDS drillkit::core)

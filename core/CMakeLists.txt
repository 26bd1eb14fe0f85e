drillkit_add_library(core
  SOURCES error.cc json_reader.cc atomic_file.cc sha256.cc csv.cc cleanup.cc output_set.cc
    exit_code.cc suggest.cc standard_io.cc number_format.cc units.cc
    settings_check.cc simd.cc vector_exp.cc parallel.cc
  DEPENDS nlohmann_json::nlohmann_json Threads::Threads)

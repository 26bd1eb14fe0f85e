drillkit_add_test(acquisition_test
  SOURCES channel_map_test.cc timestamp_test.cc recording_test.cc text_export_test.cc
          depth_health_test.cc synth_test.cc third_party_test.cc las_test.cc survey_test.cc
  DEPENDS drillkit::acquisition)

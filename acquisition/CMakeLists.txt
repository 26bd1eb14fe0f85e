find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
find_package(pugixml REQUIRED)

drillkit_add_library(acquisition
  SOURCES quantity.cc number_text.cc timestamp.cc channel_map.cc sound_file_source.cc text_export_source.cc las_source.cc
          survey.cc row_resampler.cc diggs_source.cc
          health.cc depth.cc recording.cc recording_writer.cc instrument.cc field_layout.cc
  DEPENDS drillkit::core drillkit::model PkgConfig::SNDFILE pugixml::pugixml)

drillkit_add_library(regression
  SOURCES observation.cc analysis_series.cc segmentation.cc least_squares.cc friction.cc
    depth_intervals.cc
  DEPENDS drillkit::acquisition drillkit::filters drillkit::model)

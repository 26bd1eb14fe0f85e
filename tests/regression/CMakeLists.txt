drillkit_add_test(regression_test
  SOURCES analysis_series_test.cc segmentation_test.cc depth_intervals_test.cc
  DEPENDS drillkit::regression)

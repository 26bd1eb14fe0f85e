drillkit_add_test(regression_test
  SOURCES analysis_series_test.cc segmentation_test.cc depth_intervals_test.cc rock_fits_test.cc
    least_squares_test.cc observation_table_test.cc track_test.cc fit_kernels_test.cc fit_support_test.cc
  DEPENDS drillkit::regression)

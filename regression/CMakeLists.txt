drillkit_add_library(regression
  SOURCES observation.cc analysis_series.cc segmentation.cc least_squares.cc friction.cc
    depth_intervals.cc observation_table.cc
    rock_fits.cc fit_support.cc log_linear_fit.cc rate_forms.cc rate_law_kernels.cc gram_kernels.cc fit_screens.cc recognition.cc recognition_score.cc track.cc
  DEPENDS drillkit::acquisition drillkit::filters drillkit::model drillkit::fitting)

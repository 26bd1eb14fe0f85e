drillkit_add_library(regression
  SOURCES analysis_series.cc segmentation.cc
  DEPENDS drillkit::acquisition drillkit::filters drillkit::model)

drillkit_add_library(regression
  SOURCES analysis_series.cc
  DEPENDS drillkit::acquisition drillkit::filters drillkit::model)

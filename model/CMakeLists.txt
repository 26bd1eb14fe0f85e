drillkit_add_library(model
  SOURCES drill_model.cc model_file.cc strata.cc
  DEPENDS drillkit::core)

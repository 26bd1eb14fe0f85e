drillkit_add_library(model
  SOURCES drill_model.cc model_file.cc strata.cc rock_likelihood.cc
  DEPENDS drillkit::core)

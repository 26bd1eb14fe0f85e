drillkit_add_test(model_test
  SOURCES model_file_test.cc strata_test.cc
  DEPENDS drillkit::model)

find_package(SQLite3 3.37 REQUIRED)
drillkit_add_library(store
  SOURCES fleet_store.cc
  DEPENDS drillkit::core drillkit::acquisition drillkit::model drillkit::regression drillkit::pipeline
    SQLite::SQLite3)

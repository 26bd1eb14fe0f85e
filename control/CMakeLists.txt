drillkit_add_library(control SOURCES ensemble.cc loop.cc tune.cc DEPENDS
                         drillkit::sim drillkit::model drillkit::filters Eigen3::Eigen)

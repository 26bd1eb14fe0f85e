find_package(Ceres REQUIRED)

drillkit_add_library(fitting SOURCES quiet_ceres.cc estimate.cc DEPENDS Ceres::ceres)

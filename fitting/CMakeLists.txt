drillkit_add_library(fitting SOURCES estimate.cc levenberg_marquardt.cc DEPENDS Eigen3::Eigen)

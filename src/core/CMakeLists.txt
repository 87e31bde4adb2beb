# core: scalar types (double and ceres::Jet), percentiles, 2-D geometry, the version.
dtmpc_area_library(core geometry.cc)
target_link_libraries(dtmpc_core PUBLIC Eigen3::Eigen Ceres::ceres)

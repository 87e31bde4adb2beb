# environment: the environment model the planner consumes (perception; plain data).
dtmpc_area_library(environment perception.cc)
target_link_libraries(dtmpc_environment PUBLIC Eigen3::Eigen)

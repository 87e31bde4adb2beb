# safety: chance constraints and collision ellipses.
dtmpc_area_library(safety collision_ellipse.cc)
target_link_libraries(dtmpc_safety PUBLIC dtmpc_core dtmpc_uncertainty)

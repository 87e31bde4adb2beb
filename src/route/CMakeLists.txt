# route: routes (arc length, projection) and the MPCC contouring terms.
dtmpc_area_library(route route.cc)
target_link_libraries(dtmpc_route PUBLIC dtmpc_core)

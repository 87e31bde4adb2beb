# costs: the cost terms (header-only templates).
dtmpc_area_library(costs)
target_link_libraries(dtmpc_costs INTERFACE dtmpc_core dtmpc_safety)

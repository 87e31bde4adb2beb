# uncertainty: Gaussian quantiles, projections and braking bounds (header-only templates).
dtmpc_area_library(uncertainty)
target_link_libraries(dtmpc_uncertainty INTERFACE dtmpc_core)

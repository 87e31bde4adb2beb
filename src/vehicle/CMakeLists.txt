# vehicle: the vehicle models, their parameters and integrators.
dtmpc_area_library(vehicle integrators.cc model_kind.cc models.cc vehicle_params.cc)
target_link_libraries(dtmpc_vehicle PUBLIC dtmpc_core)

# campaign: risk campaigns (spec, executors, store, audit, statistics, summary).
dtmpc_area_library(campaign
  audit.cc
  local_executor.cc
  slurm.cc
  spec.cc
  statistics.cc
  store.cc
  summary.cc
  worker_pool.cc
)
target_link_libraries(dtmpc_campaign
  PUBLIC dtmpc_core dtmpc_scenario dtmpc_sim
  PRIVATE dtmpc_io dtmpc_plot dtmpc_safety Threads::Threads)

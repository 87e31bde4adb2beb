# riccati_ipm: the interior-point backend whose Newton systems are solved by a Riccati recursion
# over the maneuver tree (docs/solvers.md). Part of dtmpc_solvers (included from its list).
target_sources(dtmpc_solvers PRIVATE
  riccati_ipm/interior_point.cc
  riccati_ipm/nlp_tree_view.cc
  riccati_ipm/ocp_tree.cc
  riccati_ipm/ocp_tree_view.cc
  riccati_ipm/riccati_ipm_solver.cc
  riccati_ipm/tree_qp.cc
  riccati_ipm/tree_riccati.cc
)
# The backends' private headers (solve_start.h) are in src/solvers/.
target_include_directories(dtmpc_solvers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# solvers: the Solver interface, the backends (Ipopt, NLopt SLSQP, Ceres) and their registry.
dtmpc_area_library(solvers
  backend_registry.cc
  ceres_solver.cc
  ipopt_solver.cc
  library_versions.cc
  mumps_interposer.cc
  nlopt_solver.cc
  solver.cc
)
target_compile_definitions(dtmpc_solvers PRIVATE DTMPC_IPOPT_VERSION="${IPOPT_VERSION}")
target_link_libraries(dtmpc_solvers
  PUBLIC dtmpc_ocp dtmpc_solver_options
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::IPOPT NLopt::nlopt_cxx Ceres::ceres
          ${CMAKE_DL_LIBS})

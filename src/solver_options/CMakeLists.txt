# solver_options: the option structs of the solvers (plain data; no other area).
dtmpc_area_library(solver_options solver_options.cc)

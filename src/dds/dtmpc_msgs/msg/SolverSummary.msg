# What the backend reported for the solve (the run log's solver). NaN where the log has null.
string name        # backend: ipopt, slsqp, ceres
string status      # success, acceptable, max_iterations, time_limit, infeasible, ...
string raw_status  # the backend's own status name
string message
int32 iterations
int32 iteration_budget  # iterations the budget stood for (solver.budget_mode iterations); 0: wall clock
float64 solve_ms
float64 setup_ms       # scene, OCP and NLP construction
float64 replan_ms      # the planner's replan as a whole: setup, solve, evaluation, decision
float64 derivative_ms
float64 function_ms
int32 kkt_factorizations  # -1: unknown
int32 kkt_solves          # -1: unknown
float64 linear_solver_ms  # NaN: unknown
int32 variables
int32 constraints
float64 objective
float64 max_violation  # the shared evaluator's largest violation (natural units)

# One maneuver branch of the plan (the run log's plan.branches[m]).
string maneuver  # name from F_DT
float64 weight   # w_m (the branches' weights sum to 1)
float64[] states  # N + 1 rows of Plan.state_layout, row-major
float64[] inputs  # N rows of Plan.input_layout, row-major

# The shared evaluator's judgement of the plan, the same for every backend (the run log's verdict).
bool ok  # accepted and within the constraint tolerance
string label
float64 total_cost
NamedValue[] cost_by_family  # drive, comfort, collision, mpcc, regularization
float64 max_violation
float64 tolerance
bool within_tolerance
float64 min_collision_distance

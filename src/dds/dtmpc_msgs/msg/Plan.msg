# One replan of `dtmpc node` (topic /dtmpc/plan): field for field the run-log record of the replan
# (step_to_json in src/runlog/run_log.cc, docs/ros2.md), so `dtmpc sim --dds` writes the same log as
# `dtmpc run`. Numbers are SI; NaN where the log writes null.
#
# For the vehicle: accepted = true or continued = true commands branch 0's inputs
# pinned_steps .. 2 pinned_steps - 1 after the pinned ones; both false (a failed or late solve
# without a safe continuation, stale or missing inputs) commands the fallback: the vehicle
# finishes what the last committed plan committed, then its Z-plan.

std_msgs/Header header  # stamp = t_s
int32 index             # replan number of this node, 0-based
float64 t_s             # stamp of the ego state the plan starts from [s]
bool accepted
bool continued          # not accepted; the branches are the previous plan's continuation, re-checked
string note             # why the plan was not accepted (empty when it was)
bool deadline_missed    # the budget ran out: the solver stopped at it, or the plan came too late
float64[] ego_measured  # the measured MPCC state x_0 (state_layout)
float64[] pinned_inputs # k rows of input_layout executed during the solve
int32 shared_until_index  # branches share support points 0..shared_until_index (2k)
int32 pinned_steps        # k
string state_layout       # "x,y,psi,v,s" or "x,y,psi,v,v_y,r,s"
string input_layout       # "delta,a,s_dot"
PlanBranch[] branches
ZPlan z_plan
NamedValue[] weights      # F_DT's weight per maneuver name
string decision           # F_DT's one-line summary
ChanceMargin[] chance_margins
CollisionDistance[] collision_distance
NamedValue[] max_violation_by_family
float64 min_chance_margin_m
float64 z_plan_margin_m
float64 min_clearance_m    # circle-ellipse clearance of the committed states [m]
float64 visible_until_s_m  # s_vis; NaN: none
float64 yield_stop_s_m     # s_MP; NaN: none
SolverSummary solver
float64 t_pin_s            # wall-clock budget of the solve [s]
Verdict verdict
ObjectPrediction[] predictions

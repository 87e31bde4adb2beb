# The measured ego state: an input of `dtmpc node` (topic /dtmpc/ego_state), the run log's
# perception.ego. A new sample triggers a replan once a replan period (k t_s) has passed since the
# last one (docs/ros2.md, "When the node plans").
#
# Units SI, positions in the scenario's Cartesian frame (header.frame_id, "map"), angles
# counter-clockwise from +x.

# stamp: measurement time, the replan time t_s of the plan that answers it. Must not go backwards.
std_msgs/Header header
float64 x_m      # position of the reference point [m]
float64 y_m
float64 psi_rad  # heading [rad]
float64 v_mps    # speed along the heading [m/s]
# True when v_y_mps and r_radps are measured (the dynamic bicycle's state); otherwise the node
# assumes steady cornering on the route for a dynamic planner model.
bool has_yaw_dynamics
float64 v_y_mps  # lateral speed [m/s]
float64 r_radps  # yaw rate [rad/s]
# Covariance of (x_m, y_m, psi_rad, v_mps, v_y_mps, r_radps), row-major, symmetric positive
# semi-definite. Checked, not used by the planner (its ego model takes the configured sigmas).
float64[36] covariance
# The inputs the vehicle executes from the stamp on while the node solves: k rows of
# (delta_rad, a_mps2, s_dot_mps) (the run log's pinned_inputs). Empty: the node assumes the vehicle
# executes what the node last commanded.
float64[] pinned_inputs

# The Z-plan (paper Lemma 1-2): full braking along the route from support point start_index (2k)
# of the preferred branch (the run log's z_plan).
int32 start_index
float64 start_s_m        # [m] along the ego route
float64 start_speed_mps  # [m/s]
float64 stop_s_m         # mean stop position of the ego's front [m]
float64 stop_sigma_m     # its standard deviation [m]
geometry_msgs/Point[] path  # positions every t_s until standstill [m] (z = 0)

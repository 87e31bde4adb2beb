# One route centre line (the run log's world.routes[i]).
string id
float64 speed_limit_mps    # > 0
float64 lane_half_width_m  # objects within it are in the lane (follow drive) [m], > 0
float64 length_m           # arc length of the polyline [m] (informative; recomputed on receipt)
# Polyline vertices [m] (z = 0), at least two, consecutive ones at least 1e-6 m apart. The route is
# the C^2 cubic spline through them (include/dtmpc/route/route.h).
geometry_msgs/Point[] centerline_m

# One predicted object over the support points 0..N (the run log's predictions[i], columnar: each
# array has one entry per support point, covariance_m2 three [xx, xy, yy], ellipse_m two
# [semi-major along heading_rad, semi-minor]; with epsilon of eq:collision_ellipse added to both
# it is the ellipse g_crc keeps clear).
string id
float64 existence_probability
float64 length_m
float64 width_m
float64[] x_m
float64[] y_m
float64[] heading_rad
float64[] speed_mps      # along its own route
float64[] covariance_m2  # position covariance [m^2]
float64[] s_m            # centre projected on the ego route (eq:cartesian2frenet)
float64[] d_m
float64[] sigma_lon_m    # projected standard deviations (eq:projection)
float64[] sigma_lat_m
float64[] speed_along_mps  # velocity component along the ego route
bool[] near_route
bool[] follow            # in the ego lane ahead: the follow-drive constraint applies
float64[] ellipse_m      # occupancy ellipse (without epsilon)

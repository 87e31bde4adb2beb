# One perceived object o_i (paper Section III): a Gaussian estimate of its state, the probability
# that it exists, its class and the routes it may follow (the run log's perception.objects[i]).

uint8 CLASS_UNKNOWN=0
uint8 CLASS_CAR=1
uint8 CLASS_TRUCK=2
uint8 CLASS_MOTORCYCLE=3
uint8 CLASS_BICYCLE=4
uint8 CLASS_PEDESTRIAN=5

string id     # stable across samples (the planner tracks objects by it), unique in a list
# Hypothesis group of F_DT: objects of one group exist together. Empty: the object's own id.
string group
uint8 object_class  # CLASS_*; every class is planned for as a vehicle on its route
float64 x_m          # measured position of the centre [m]
float64 y_m
float64 heading_rad  # measured heading [rad]
float64 speed_mps    # measured speed along its route [m/s], >= 0
# Covariance Sigma_x of (x_m, y_m) [m^2], row-major [xx, xy, yx, yy], symmetric positive
# semi-definite.
float64[4] covariance_m2
float64 sigma_speed_mps        # standard deviation of speed_mps [m/s], >= 0
float64 existence_probability  # P(the object exists), in [0, 1]
float64 length_m               # footprint along the heading [m], > 0
float64 width_m                # footprint across the heading [m], > 0
# At least one; probabilities sum to at most 1. One route: the object follows it (id kept). Several:
# each becomes its own hypothesis "<id>@<route>" with existence existence_probability x
# probability, in its own group "<group>@<route>".
RouteHypothesis[] routes

# Visible free distances (paper Section IV-C): an input of `dtmpc node` (topic /dtmpc/visibility),
# the run log's perception.ego_visible_m and perception.crossing_visible_m.
std_msgs/Header header
# Free distance along the ego route ahead of the ego's projected position [m], >= 0 (s_vis of
# eq:chance_constraints_braking is the ego's s plus this).
float64 ego_visible_m
# Per intersection of the scenario: visible distance along the crossing route, upstream from the
# merge point [m], >= 0.
float64[] crossing_visible_m
# The intersection ids, same order (the scenario's). Empty: the scenario's order is assumed.
string[] intersection_ids

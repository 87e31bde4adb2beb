# Maneuver weights overriding F_DT (topic /dtmpc/weights_override, optional). Each entry sets the
# weight w_m of the branch with that maneuver name; the weights are then normalised to sum to 1.
# An empty list clears the override.
std_msgs/Header header
NamedValue[] weights  # name: maneuver (e.g. "group_a", "no_phantom"), value: weight >= 0

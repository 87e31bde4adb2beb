# The perceived objects O_E without the ego: an input of `dtmpc node` (topic /dtmpc/objects).
# stamp: measurement time; must not go backwards, and must not lag the ego state by more than the
# node's stale threshold.
std_msgs/Header header
Object[] objects

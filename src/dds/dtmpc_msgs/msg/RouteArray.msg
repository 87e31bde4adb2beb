# The route map: an input of `dtmpc node` (topic /dtmpc/routes, transient-local like a latched
# ROS map). Routes replace the node's route of the same id or add one; an object may refer to any.
std_msgs/Header header
Route[] routes

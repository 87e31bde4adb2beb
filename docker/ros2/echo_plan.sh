#!/usr/bin/env bash
# The ros2 service of docker/compose.yaml: builds dtmpc_msgs in a colcon workspace and echoes
# /dtmpc/plan (docs/ros2.md). The image must provide ros2cli and rmw_cyclonedds_cpp
# (ros:<distro>-ros-base plus ros-<distro>-rmw-cyclonedds-cpp); the check below says which
# package is missing instead of failing later.
set -euo pipefail
source "/opt/ros/${ROS_DISTRO}/setup.bash"
if ! ros2 pkg prefix rmw_cyclonedds_cpp > /dev/null 2>&1; then
  echo "echo_plan.sh: this image has no rmw_cyclonedds_cpp; install ros-${ROS_DISTRO}-rmw-cyclonedds-cpp" >&2
  exit 1
fi
cd /ws
colcon build --packages-select dtmpc_msgs
source install/setup.bash
ros2 topic list -t
exec ros2 topic echo /dtmpc/plan dtmpc_msgs/msg/Plan

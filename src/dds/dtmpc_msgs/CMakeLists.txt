# The ROS 2 interface package of dtmpc, built by colcon in a ROS 2 workspace (docs/ros2.md):
#   colcon build --base-paths path/to/dtmpc/src/dds/dtmpc_msgs
# dtmpc's own build does not use this file: it generates DDS IDL from the same msg/*.msg
# (src/dds/CMakeLists.txt), so both always agree on the wire.
cmake_minimum_required(VERSION 3.8)
project(dtmpc_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

file(GLOB msg_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME}
  ${msg_files}
  DEPENDENCIES std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

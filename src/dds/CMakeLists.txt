# ROS 2-compatible data exchange over Cyclone DDS (docs/ros2.md).
#
# 1. dtmpc_msg2idl turns the .msg files of the ROS 2 package dtmpc_msgs/ and of the standard ROS
#    types in ros_interfaces/ into DDS IDL (pkg::msg::dds_::Name_, include/dtmpc/dds/msg_idl.h)
#    and a table of their RIHS01 type hashes (type_hashes.cc, include/dtmpc/dds/type_hash.h);
# 2. idlc compiles that IDL to C types and descriptors, every struct @final (XCDR1), as
#    rmw_cyclonedds_cpp registers them;
# 3. dtmpc_dds, the area library, holds the adapter, the QoS and the entities, the node and the
#    simulator.

add_library(dtmpc_msg_idl STATIC msg_idl.cc type_hash.cc)
target_include_directories(dtmpc_msg_idl PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(dtmpc_msg_idl PRIVATE dtmpc_warnings OpenSSL::Crypto)

add_executable(dtmpc_msg2idl msg2idl_main.cc)
target_link_libraries(dtmpc_msg2idl PRIVATE dtmpc_msg_idl dtmpc_warnings)

file(GLOB dtmpc_msg_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtmpc_msgs/msg/*.msg)
file(GLOB ros_msg_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ros_interfaces/*/msg/*.msg)
set(msg_files ${dtmpc_msg_files} ${ros_msg_files})
set(idl_dir ${CMAKE_CURRENT_BINARY_DIR}/idl)
set(idl_files "")
foreach(msg IN LISTS msg_files)
  get_filename_component(name ${msg} NAME_WE)
  get_filename_component(msg_dir ${msg} DIRECTORY)
  get_filename_component(pkg_dir ${msg_dir} DIRECTORY)
  get_filename_component(pkg ${pkg_dir} NAME)
  list(APPEND idl_files ${idl_dir}/${pkg}/msg/${name}.idl)
endforeach()
add_custom_command(
  OUTPUT ${idl_files} ${idl_dir}/type_hashes.cc
  COMMAND dtmpc_msg2idl ${idl_dir} ${msg_files}
  DEPENDS dtmpc_msg2idl ${msg_files}
  COMMENT "Generating DDS IDL from ${CMAKE_CURRENT_SOURCE_DIR}/{dtmpc_msgs,ros_interfaces}"
  VERBATIM)

idlc_generate(TARGET dtmpc_msgs_idl FILES ${idl_files} BASE_DIR ${idl_dir} INCLUDES ${idl_dir}
              DEFAULT_EXTENSIBILITY final)

# The generated C types, compiled once.
add_library(dtmpc_msgs_c STATIC)
target_link_libraries(dtmpc_msgs_c PRIVATE dtmpc_msgs_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(dtmpc_msgs_c PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# The loopback configuration, compiled in from its one source file.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml DTMPC_LOOPBACK_XML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS cyclonedds-loopback.xml)
configure_file(loopback_config.cc.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cc @ONLY)

dtmpc_area_library(dds
  adapter.cc
  plan_adapter.cc
  dds_sim.cc
  node.cc
  plan_feed.cc
  entities.cc
  qos.cc
  ros_views.cc
  ros_graph.cc
  stamp.cc
  ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cc
  ${idl_dir}/type_hashes.cc
)
target_link_libraries(dtmpc_dds
  PUBLIC dtmpc_environment dtmpc_planner dtmpc_scenario dtmpc_sim dtmpc_msgs_c CycloneDDS::ddsc
  PRIVATE dtmpc_runlog dtmpc_safety dtmpc_solvers)

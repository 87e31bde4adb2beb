# ROS 2-compatible data exchange over Cyclone DDS (docs/ros2.md). Tests that open DDS participants
# use the loopback configuration and domain ids 100-199, one per test, so parallel runs never meet.
set_property(DIRECTORY PROPERTY LABELS dds)

dtmpc_test(dds_msg_idl_test msg_idl_test.cc)
target_link_libraries(dds_msg_idl_test PRIVATE dtmpc_msg_idl)
target_compile_definitions(dds_msg_idl_test
  PRIVATE DTMPC_MSGS_DIR="${PROJECT_SOURCE_DIR}/src/dds/dtmpc_msgs")

dtmpc_test(dds_adapter_test adapter_test.cc)
target_link_libraries(dds_adapter_test PRIVATE dtmpc_dds)

# DDS domain ids of the tests (each test its own): 100-103 serialization_test.
dtmpc_test(dds_serialization_test serialization_test.cc)
target_link_libraries(dds_serialization_test PRIVATE dtmpc_dds)

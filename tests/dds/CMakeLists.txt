# ROS 2-compatible data exchange over Cyclone DDS (docs/ros2.md). Tests that open DDS participants
# use the loopback configuration and domain ids 100-199, one per test, so parallel runs never meet.
set_property(DIRECTORY PROPERTY LABELS dds)

dtmpc_test(dds_msg_idl_test msg_idl_test.cc type_hash_test.cc)
target_link_libraries(dds_msg_idl_test PRIVATE dtmpc_msg_idl)
target_compile_definitions(dds_msg_idl_test
  PRIVATE DTMPC_MSGS_DIR="${PROJECT_SOURCE_DIR}/src/dds/dtmpc_msgs"
          DTMPC_ROS_INTERFACES_DIR="${PROJECT_SOURCE_DIR}/src/dds/ros_interfaces")

dtmpc_test(dds_adapter_test adapter_test.cc fuzz_findings_test.cc)
target_link_libraries(dds_adapter_test PRIVATE dtmpc_runlog)

# DDS domain ids of the tests (each test its own): 100-104 serialization_test.
dtmpc_test(dds_serialization_test serialization_test.cc)
target_link_libraries(dds_serialization_test PRIVATE dtmpc_runlog)

# Tests that run the dtmpc executable as node and sim processes. They stop their processes by pid
# (tests/dds/child_process.h) and bound every wait; the children bound their own life as well
# (--run-for, --wait-for-node), so nothing outlives a test killed at the CTest timeout.
function(dtmpc_dds_process_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dtmpc_dds dtmpc_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE DTMPC_EXE="$<TARGET_FILE:dtmpc>")
  dtmpc_test_compile_options(${name})
  dtmpc_precompiled_headers(${name} TEST)
  add_dependencies(${name} dtmpc)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900)
endfunction()

# 120-121: two_process_loop_test.
dtmpc_dds_process_test(dds_two_process_loop_test two_process_loop_test.cc)

# 110-111: discovery_test.
dtmpc_dds_process_test(dds_discovery_test discovery_test.cc)

# 140: ddsperf ping/pong (cyclonedds-tools) with the loopback configuration.
find_program(DTMPC_DDSPERF ddsperf REQUIRED)
add_test(NAME dds_ddsperf_pingpong
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ddsperf_pingpong.sh
                 ${PROJECT_SOURCE_DIR}/src/dds/cyclonedds-loopback.xml 140
                 ${CMAKE_CURRENT_BINARY_DIR}/ddsperf)
set_tests_properties(dds_ddsperf_pingpong PROPERTIES TIMEOUT 120 LABELS dds)

# 130-134: fault_test.
dtmpc_dds_process_test(dds_fault_test fault_test.cc)

# 112-113, 116: plan_feed_test (the dashboard's view of /dtmpc/plan).
dtmpc_test(dds_plan_feed_test plan_feed_test.cc)
target_link_libraries(dds_plan_feed_test PRIVATE dtmpc_runlog)

# 114-115: serve_dds_test (`dtmpc serve --dds` as a process, with a node and a sim).
dtmpc_dds_process_test(dds_serve_test serve_dds_test.cc)
target_link_libraries(dds_serve_test PRIVATE PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(dds_serve_test PRIVATE DTMPC_BINARY="$<TARGET_FILE:dtmpc>")

# 211-232 (a free one, chosen at run time): fastdds_interop_test, against Fast DDS 2.9 (Debian's
# libfastrtps-dev) with types fastddsgen generates from the test's own IDL (fastdds/). Fast DDS
# cannot carry Cyclone's discovery tag, so the test picks a domain of that range no one uses.
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_program(DTMPC_FASTDDSGEN fastddsgen)
find_program(DTMPC_JAVA java)
if(TARGET fastrtps AND TARGET fastcdr AND DTMPC_FASTDDSGEN AND DTMPC_JAVA)
  set(fastdds_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds_gen)
  set(fastdds_gen_files ${fastdds_gen_dir}/ros2_types.h ${fastdds_gen_dir}/ros2_types.cxx
                        ${fastdds_gen_dir}/ros2_typesPubSubTypes.h
                        ${fastdds_gen_dir}/ros2_typesPubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${fastdds_gen_files}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${fastdds_gen_dir}
    COMMAND ${DTMPC_FASTDDSGEN} -replace -d ${fastdds_gen_dir}
            ${CMAKE_CURRENT_SOURCE_DIR}/fastdds/ros2_types.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fastdds/ros2_types.idl
    COMMENT "fastddsgen: the Fast DDS types of tests/dds/fastdds/ros2_types.idl"
    VERBATIM)
  # The generated code is eProsima's, compiled without dtmpc's warning flags.
  add_library(dds_fastdds_types STATIC ${fastdds_gen_dir}/ros2_types.cxx
                                       ${fastdds_gen_dir}/ros2_typesPubSubTypes.cxx)
  target_include_directories(dds_fastdds_types SYSTEM PUBLIC ${fastdds_gen_dir})
  target_link_libraries(dds_fastdds_types PUBLIC fastrtps fastcdr)
  add_executable(dds_fastdds_peer fastdds/peer.cc)
  target_link_libraries(dds_fastdds_peer PRIVATE dds_fastdds_types nlohmann_json::nlohmann_json
                                                 Threads::Threads dtmpc_warnings)

  dtmpc_dds_process_test(dds_fastdds_interop_test fastdds_interop_test.cc)
  add_dependencies(dds_fastdds_interop_test dds_fastdds_peer)
  target_link_libraries(dds_fastdds_interop_test PRIVATE dtmpc_runlog)  # reads the sim's run log
  target_compile_definitions(dds_fastdds_interop_test
    PRIVATE DTMPC_FASTDDS_PEER="$<TARGET_FILE:dds_fastdds_peer>"
            DTMPC_FASTDDS_PROFILE="${CMAKE_CURRENT_SOURCE_DIR}/fastdds/fastdds-loopback.xml")
elseif(DTMPC_REQUIRE_FASTDDS)
  message(FATAL_ERROR
    "dtmpc: the Fast DDS interop test needs Debian's libfastrtps-dev, fastddsgen and a Java "
    "runtime (default-jre-headless); scripts/install-deps.sh installs them. "
    "(DTMPC_REQUIRE_FASTDDS is ON in the ci preset.)")
else()
  message(STATUS
    "dtmpc: dds_fastdds_interop_test skipped: libfastrtps-dev, fastddsgen or java missing "
    "(scripts/install-deps.sh installs them)")
endif()

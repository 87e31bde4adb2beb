include(GoogleTest)

# dtmpc_test(<name> <sources...>): one GoogleTest executable registered with CTest, linked with
# the library of its area (tests/<area>/ tests dtmpc_<area>); a test that also uses a higher
# area links it in its directory's CMakeLists.txt.
function(dtmpc_test name)
  add_executable(${name} ${ARGN})
  get_filename_component(area ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  if(TARGET dtmpc_${area})
    target_link_libraries(${name} PRIVATE dtmpc_${area})
  endif()
  target_link_libraries(${name} PRIVATE dtmpc_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endfunction()

# One directory per area, mirroring include/dtmpc/<area>/.
foreach(area IN ITEMS deps uncertainty safety costs route vehicle ocp solvers environment planner sim scenario commonroad campaign eval io runlog cli plot results dds layering server)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

include(GoogleTest)

# dtmpc_test(<name> <sources...>): one GoogleTest executable registered with CTest.
function(dtmpc_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dtmpc_lib dtmpc_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endfunction()

# One directory per area, mirroring include/dtmpc/<area>/.
foreach(area IN ITEMS deps uncertainty safety costs route vehicle ocp solvers environment planner sim scenario commonroad campaign eval io cli plot results dds layering server)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

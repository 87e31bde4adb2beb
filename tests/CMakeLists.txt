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
  dtmpc_test_compile_options(${name})
  dtmpc_precompiled_headers(${name} TEST)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endfunction()

# The sample run log the page's tests read (web/test), written by the build with `dtmpc run` in
# the iterations budget mode (the same file on every machine) whenever dtmpc or the scenario
# changes; the run-log schema test validates it too.
set(DTMPC_SAMPLE_RUN ${PROJECT_BINARY_DIR}/tests/data/sample_run.json CACHE INTERNAL
    "the build's sample run log")
add_custom_command(
  OUTPUT ${DTMPC_SAMPLE_RUN}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/tests/data
  COMMAND $<TARGET_FILE:dtmpc> run phantom_cleared --deterministic --quiet
          --set loop.duration_s=3.0 --out ${DTMPC_SAMPLE_RUN}
  DEPENDS dtmpc ${PROJECT_SOURCE_DIR}/scenarios/phantom_cleared.json
          ${PROJECT_SOURCE_DIR}/scenarios/defaults.json
  COMMENT "tests: the sample run log (dtmpc run phantom_cleared --deterministic, 3 s)"
  VERBATIM)
add_custom_target(dtmpc_sample_run ALL DEPENDS ${DTMPC_SAMPLE_RUN})

# Debian's python3 with python3-jsonschema (scripts/install-deps.sh) checks JSON Schemas.
find_program(DTMPC_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

# One directory per area, mirroring include/dtmpc/<area>/.
foreach(area IN ITEMS deps core uncertainty safety costs route vehicle ocp solvers environment planner sim scenario commonroad campaign eval io runlog cli plot results dds layering server style)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

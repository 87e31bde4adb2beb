# Layering (docs/architecture.md): the areas of src/CMakeLists.txt and their stated edges.
include(${PROJECT_BINARY_DIR}/layering/areas.cmake)

# The include rule: every edge downward, every #include of src/ and include/dtmpc/ stated by its
# area's target_link_libraries (a script over the source tree, no build needed).
add_test(NAME layering.include_rules
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -DAREAS=${PROJECT_BINARY_DIR}/layering/areas.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.cmake)

# The rule fails where it must: on the fixture, whose low area includes its high one without
# linking it, and whose mid area links its high one (an upward edge, a cycle with high).
add_test(NAME layering.include_rules_self_test
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixture
                 -DAREAS=${CMAKE_CURRENT_SOURCE_DIR}/fixture/areas.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.cmake)
set_tests_properties(layering.include_rules_self_test PROPERTIES PASS_REGULAR_EXPRESSION
  "upward edge: dtmpc_mid links dtmpc_high.*src/low/low.cc includes dtmpc/high/high.h, but dtmpc_low does not link dtmpc_high")

# The link check, part of the build: every area library linked whole (every object file) into an
# empty program with only the libraries it states, so a call into an area it does not link is an
# undefined reference here, whatever the programs that link everything would resolve.
foreach(area IN LISTS DTMPC_AREAS)
  get_target_property(type dtmpc_${area} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    add_executable(layering_link_${area} link_check_main.cc)
    target_link_libraries(layering_link_${area}
                          PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,dtmpc_${area}>")
  endif()
endforeach()

# docs/architecture.md's target graph equals CMake's (a scratch configure with --graphviz; no
# build), which has no cycle and no upward edge.
add_test(NAME layering.architecture_graph
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/architecture-graph.sh --check
                 --build ${CMAKE_CURRENT_BINARY_DIR}/graph)
set_tests_properties(layering.architecture_graph PROPERTIES TIMEOUT 600)

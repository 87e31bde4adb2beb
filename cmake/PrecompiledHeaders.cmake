# Precompiled headers. Nearly every translation unit of dtmpc parses the same system headers
# (the standard library, Eigen, ceres/jet.h, nlohmann/json; GoogleTest in the tests) before a
# line of its own: about two thirds of a typical test's compile time. They are compiled once per
# build into the two header targets below, and every dtmpc library, test and executable reuses
# them (target_precompile_headers REUSE_FROM), so only the project's own code is parsed per file.
#
# The precompiled header is included in front of every source: a source that forgets one of
# these system headers still compiles. scripts/tidy.sh checks sources without it, and
# -DDTMPC_PRECOMPILED_HEADERS=OFF builds them as written. -Winvalid-pch (added by CMake) under
# -Werror turns a header the compiler cannot reuse (different flags) into an error, not a
# silent slow build.
include_guard(GLOBAL)

# dtmpc_test_compile_options(<target>): the tests' code is compiled at -O1 in a Release build.
# A test asserts behaviour; the library code it runs is compiled at -O3 as users get it, while
# -O3 on GoogleTest's assertion macros costs 30-45 % more compile time for no test that runs
# measurably faster.
function(dtmpc_test_compile_options target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
endfunction()

option(DTMPC_PRECOMPILED_HEADERS "Precompile the system headers every translation unit uses" ON)

set(DTMPC_PCH_HEADERS
  <algorithm> <array> <atomic> <chrono> <cmath> <cstddef> <cstdint> <cstdio> <cstdlib> <cstring>
  <deque> <filesystem> <fstream> <functional> <iomanip> <iostream> <limits> <map> <memory>
  <mutex> <numeric> <optional> <set> <sstream> <stdexcept> <string> <string_view> <thread>
  <tuple> <unordered_map> <utility> <variant> <vector>
  <Eigen/Dense> <ceres/jet.h> <nlohmann/json.hpp>)

if(DTMPC_PRECOMPILED_HEADERS)
  # With libstdc++ precompiled, GCC 12 no longer treats std::string code inlined into the
  # project's functions as system code and reports memcpy bounds it cannot prove in
  # char_traits::copy at -O3 (-Wstringop-overflow, -Wstringop-overread, -Warray-bounds: false
  # positives of the same family as -Wrestrict's in the top-level CMakeLists.txt).
  target_compile_options(
    dtmpc_warnings INTERFACE
    "$<$<CXX_COMPILER_ID:GNU>:-Wno-stringop-overflow;-Wno-stringop-overread;-Wno-array-bounds>")
  set(dir ${PROJECT_BINARY_DIR}/pch)
  # An empty C and C++ source each: a target that reuses a header reuses it for every language it
  # compiles: C sources (the idlc-generated types) get a header of <stddef.h> only.
  file(CONFIGURE OUTPUT ${dir}/empty.cc CONTENT "// The translation unit of a precompiled header.\n")
  file(CONFIGURE OUTPUT ${dir}/empty.c
       CONTENT "/* The translation unit of a precompiled header. */\ntypedef int dtmpc_pch_unit;\n")
  set(headers "")
  foreach(header IN LISTS DTMPC_PCH_HEADERS)
    string(REPLACE ">" "$<ANGLE-R>" header "${header}")  # a '>' would end the expression
    list(APPEND headers "$<$<COMPILE_LANGUAGE:CXX>:${header}>")
  endforeach()
  list(APPEND headers "$<$<COMPILE_LANGUAGE:C>:<stddef.h$<ANGLE-R>>")
  # dtmpc_pch: the libraries' and executables' header.
  add_library(dtmpc_pch OBJECT ${dir}/empty.cc ${dir}/empty.c)
  target_link_libraries(dtmpc_pch PRIVATE dtmpc_warnings Eigen3::Eigen nlohmann_json::nlohmann_json)
  target_precompile_headers(dtmpc_pch PRIVATE ${headers})
  # dtmpc_test_pch: the same plus GoogleTest, for the tests (at their optimization level).
  if(DTMPC_BUILD_TESTS)
    add_library(dtmpc_test_pch OBJECT ${dir}/empty.cc ${dir}/empty.c)
    dtmpc_test_compile_options(dtmpc_test_pch)
    target_link_libraries(dtmpc_test_pch PRIVATE dtmpc_warnings Eigen3::Eigen
                          nlohmann_json::nlohmann_json GTest::gtest)
    target_precompile_headers(dtmpc_test_pch PRIVATE ${headers}
                              "$<$<COMPILE_LANGUAGE:CXX>:<gtest/gtest.h$<ANGLE-R>>")
  endif()
endif()

# dtmpc_precompiled_headers(<target> [TEST]): <target> reuses the precompiled header (the tests'
# with TEST). Nothing when DTMPC_PRECOMPILED_HEADERS is off.
function(dtmpc_precompiled_headers target)
  cmake_parse_arguments(arg "TEST" "" "" ${ARGN})
  if(NOT DTMPC_PRECOMPILED_HEADERS)
    return()
  endif()
  if(arg_TEST)
    target_precompile_headers(${target} REUSE_FROM dtmpc_test_pch)
  else()
    target_precompile_headers(${target} REUSE_FROM dtmpc_pch)
  endif()
endfunction()

cmake_minimum_required(VERSION 3.25)
project(dtmpc VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Decision-theoretic MPC: motion planning with weighted maneuver preferences under uncertainty")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DTMPC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
option(DTMPC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DTMPC_REQUIRE_FASTDDS "Fail the configure step when the Fast DDS interop test cannot be built (on in CI)" OFF)

add_library(dtmpc_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s
# std::string concatenation at -O3 (GCC bug 105329).
target_compile_options(dtmpc_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                       $<$<BOOL:${DTMPC_WARNINGS_AS_ERRORS}>:-Werror>)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(Sanitizers)
include(PrecompiledHeaders)

add_subdirectory(src)
if(DTMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DTMPC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(web)

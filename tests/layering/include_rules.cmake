# Include rules between the layers, checked on the source tree:
#   cmake -DROOT=<repository root> -P tests/layering/include_rules.cmake
# Each rule names directories and the #include targets they must not use.
# Fails (non-zero exit) listing every offending line.

if(NOT DEFINED ROOT)
  message(FATAL_ERROR "pass -DROOT=<repository root>")
endif()

set(violations "")

# forbid(<rule> DIRS <dir>... PATTERN <regex> [EXCEPT <regex>]): no file under
# the DIRS (relative to ROOT, recursively) has an #include whose target matches
# PATTERN, unless it also matches EXCEPT.
function(forbid rule)
  cmake_parse_arguments(arg "" "PATTERN;EXCEPT" "DIRS" ${ARGN})
  foreach(dir IN LISTS arg_DIRS)
    if(NOT IS_DIRECTORY ${ROOT}/${dir})
      list(APPEND violations "${rule}: directory ${dir} does not exist")
      continue()
    endif()
    file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/${dir}/*.h ${ROOT}/${dir}/*.cc)
    foreach(f IN LISTS files)
      file(STRINGS ${ROOT}/${f} lines REGEX "^[ \t]*#[ \t]*include")
      foreach(line IN LISTS lines)
        string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*$" "\\1" target "${line}")
        if(target MATCHES "${arg_PATTERN}" AND NOT (arg_EXCEPT AND target MATCHES "${arg_EXCEPT}"))
          list(APPEND violations "${rule}: ${f} includes ${target}")
        endif()
      endforeach()
    endforeach()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

# Issue 15.1: the planner consumes the environment model, never the simulator.
forbid("the planner includes the simulator"
       DIRS include/dtmpc/planner src/planner
       PATTERN "^dtmpc/sim/")
# The environment model is plain data: it depends on no other dtmpc layer.
forbid("the environment model includes another layer"
       DIRS include/dtmpc/environment src/environment
       PATTERN "^dtmpc/" EXCEPT "^dtmpc/environment/")

list(LENGTH violations count)
if(count GREATER 0)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "${count} include rule violation(s):\n  ${text}")
endif()
message(STATUS "include rules hold")

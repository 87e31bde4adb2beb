# Include rules between the layers, checked on the source tree:
#   cmake -DROOT=<repository root> -P tests/layering/include_rules.cmake
# Each rule names files and the #include targets they must not use. Fails
# (non-zero exit) listing every offending line.

if(NOT DEFINED ROOT)
  message(FATAL_ERROR "pass -DROOT=<repository root>")
endif()

set(violations "")

# forbid(<rule> FILES <glob>... PATTERN <regex> [EXCEPT <regex>]): no file
# matching the globs (relative to ROOT, recursive) has an #include whose
# target matches PATTERN, unless the target also matches EXCEPT. A glob that
# matches nothing is a violation too (the rule would hold vacuously).
function(forbid rule)
  cmake_parse_arguments(arg "" "PATTERN;EXCEPT" "FILES" ${ARGN})
  foreach(glob IN LISTS arg_FILES)
    file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/${glob})
    if(NOT files)
      list(APPEND violations "${rule}: no file matches ${glob}")
    endif()
    foreach(f IN LISTS files)
      file(STRINGS ${ROOT}/${f} lines REGEX "^[ \t]*#[ \t]*include")
      foreach(line IN LISTS lines)
        string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*$" "\\1" target
                             "${line}")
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
       FILES include/dtmpc/planner/* src/planner/*
       PATTERN "^dtmpc/sim/")
# The environment model is plain data: it depends on no other dtmpc layer.
forbid("the environment model includes another layer"
       FILES include/dtmpc/environment/* src/environment/*
       PATTERN "^dtmpc/" EXCEPT "^dtmpc/environment/")
# Issue 15.2: the scenario format knows no solver and no OCP instance; it
# embeds plain option structs (ocp/ocp_options.h, solver_options/).
forbid("the scenario format includes the solver interface or the OCP"
       FILES include/dtmpc/scenario/*.h
       PATTERN "^dtmpc/(solvers/|ocp/ocp_problem\\.h)")
# Option headers are plain data: solver_options/ includes nothing of dtmpc
# beyond itself, ocp/ocp_options.h nothing of ocp/ or solvers/.
forbid("a solver option header includes another layer"
       FILES include/dtmpc/solver_options/* src/solver_options/*
       PATTERN "^dtmpc/" EXCEPT "^dtmpc/solver_options/")
forbid("the OCP option header includes the OCP or the solver interface"
       FILES include/dtmpc/ocp/ocp_options.h
       PATTERN "^dtmpc/(ocp|solvers)/" EXCEPT "^dtmpc/ocp/[a-z_]*_options\\.h$")

list(LENGTH violations count)
if(count GREATER 0)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "${count} include rule violation(s):\n  ${text}")
endif()
message(STATUS "include rules hold")

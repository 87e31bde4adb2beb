# The layering of the areas, checked on the source tree against the targets CMake configured:
#   cmake -DROOT=<repository root> -DAREAS=<build>/layering/areas.cmake -P include_rules.cmake
# AREAS is written by src/CMakeLists.txt: DTMPC_AREAS (low to high) and, per area, its target
# and the areas its target_link_libraries state. The rules:
#   1. every directory of src/ and include/dtmpc/ is an area (no file escapes the rules);
#   2. an area links only areas before it in DTMPC_AREAS (no upward edge, hence no cycle);
#   3. every #include "dtmpc/<other>/..." of an area's sources (src/<area>/) and public headers
#      (include/dtmpc/<area>/) names an area it links, and no #include reaches into another
#      directory with "../";
#   4. every area it links is included somewhere (the stated edges are the include graph);
#   5. the finer rules below, within areas.
# Fails (non-zero exit) listing every offending line.

cmake_minimum_required(VERSION 3.25)

if(NOT DEFINED ROOT OR NOT DEFINED AREAS)
  message(FATAL_ERROR "pass -DROOT=<repository root> -DAREAS=<build>/layering/areas.cmake")
endif()
include(${AREAS})

set(violations "")

# Rule 1: the directories are the areas.
foreach(top IN ITEMS src include/dtmpc)
  file(GLOB entries RELATIVE ${ROOT}/${top} ${ROOT}/${top}/*)
  foreach(e IN LISTS entries)
    if(IS_DIRECTORY ${ROOT}/${top}/${e} AND NOT e IN_LIST DTMPC_AREAS)
      list(APPEND violations "${top}/${e}/ is not an area (src/CMakeLists.txt DTMPC_AREAS)")
    elseif(NOT IS_DIRECTORY ${ROOT}/${top}/${e} AND top STREQUAL "include/dtmpc")
      list(APPEND violations "include/dtmpc/${e} belongs to no area (include/dtmpc/<area>/)")
    endif()
  endforeach()
endforeach()

# Rule 2: edges point down the list.
set(rank 0)
foreach(area IN LISTS DTMPC_AREAS)
  set(rank_${area} ${rank})
  math(EXPR rank "${rank} + 1")
endforeach()
foreach(area IN LISTS DTMPC_AREAS)
  set(deps ${DTMPC_AREA_${area}})
  list(POP_FRONT deps target)
  set(deps_${area} ${deps})
  foreach(dep IN LISTS deps)
    if(NOT rank_${dep} LESS rank_${area})
      list(APPEND violations
           "upward edge: ${target} links dtmpc_${dep}, which is not below ${area} in DTMPC_AREAS")
    endif()
  endforeach()
endforeach()

# Rules 3 and 4, one area at a time.
foreach(area IN LISTS DTMPC_AREAS)
  file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/src/${area}/*.h ${ROOT}/src/${area}/*.cc
       ${ROOT}/src/${area}/*.in ${ROOT}/include/dtmpc/${area}/*.h)
  set(used "")
  foreach(f IN LISTS files)
    file(STRINGS ${ROOT}/${f} lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*$" "\\1" inc
                           "${line}")
      if(inc MATCHES "^\\.\\./")
        list(APPEND violations "${f} includes ${inc}: use the include path (dtmpc/<area>/...)")
      elseif(inc MATCHES "^dtmpc/([^/]+)/")
        set(other ${CMAKE_MATCH_1})
        if(other STREQUAL area)
          continue()
        elseif(NOT other IN_LIST DTMPC_AREAS)
          list(APPEND violations "${f} includes ${inc}, which is in no area")
        elseif(NOT other IN_LIST deps_${area})
          list(APPEND violations
               "${f} includes ${inc}, but dtmpc_${area} does not link dtmpc_${other}")
        else()
          list(APPEND used ${other})
        endif()
      elseif(inc MATCHES "^dtmpc/[^/]+$")
        list(APPEND violations "${f} includes ${inc}, which is in no area")
      endif()
    endforeach()
  endforeach()
  foreach(dep IN LISTS deps_${area})
    if(NOT dep IN_LIST used)
      list(APPEND violations
           "dtmpc_${area} links dtmpc_${dep}, but nothing of ${area} includes dtmpc/${dep}/")
    endif()
  endforeach()
endforeach()

# Rule 5: the finer rules. forbid(<rule> FILES <glob>... PATTERN <regex> [EXCEPT <regex>]): no
# file matching the globs (relative to ROOT, recursive) has an #include whose target matches
# PATTERN, unless the target also matches EXCEPT. A glob that matches nothing is a violation too
# (the rule would hold vacuously).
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

# The scenario format embeds plain option structs (ocp/ocp_options.h, solver_options/), never
# an OCP instance.
forbid("the scenario format includes the OCP"
       FILES include/dtmpc/scenario/*.h
       PATTERN "^dtmpc/ocp/" EXCEPT "^dtmpc/ocp/[a-z_]*_options\\.h$")
# The OCP's option header is plain data: nothing of ocp/ but other option headers.
forbid("the OCP option header includes the OCP"
       FILES include/dtmpc/ocp/ocp_options.h
       PATTERN "^dtmpc/ocp/" EXCEPT "^dtmpc/ocp/[a-z_]*_options\\.h$")

list(LENGTH violations count)
if(count GREATER 0)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "${count} layering violation(s):\n  ${text}")
endif()
list(LENGTH DTMPC_AREAS n)
message(STATUS "layering holds: ${n} areas, every edge downward, every include stated")

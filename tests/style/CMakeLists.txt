# Code style: every C++ source and header of include/, src/ and tests/ is clang-format clean
# (.clang-format; Debian 12's clang-format 14). `clang-format --dry-run -Werror` changes nothing
# and names each file and line that differs; `clang-format -i <file>` formats it.
find_program(DTMPC_CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED
             DOC "clang-format (scripts/install-deps.sh)")
file(GLOB_RECURSE dtmpc_style_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/*.h
     ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/src/*.cc
     ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/tests/*.cc)
# The fixture of the self test below is unformatted on purpose.
list(FILTER dtmpc_style_sources EXCLUDE REGEX "/tests/style/fixture/")
add_test(NAME style.clang_format
         COMMAND ${DTMPC_CLANG_FORMAT} --dry-run -Werror ${dtmpc_style_sources}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The check fails where it must: on a file with its includes out of order and badly spaced code.
add_test(NAME style.clang_format_self_test
         COMMAND ${DTMPC_CLANG_FORMAT} --dry-run -Werror
                 --style=file:${PROJECT_SOURCE_DIR}/.clang-format
                 ${CMAKE_CURRENT_SOURCE_DIR}/fixture/unformatted.cc)
set_tests_properties(style.clang_format_self_test PROPERTIES
  PASS_REGULAR_EXPRESSION "unformatted.cc:1:[0-9]+: error: code should be clang-formatted")

# The dashboard's front end (served by `dtmpc serve` from web/dist/):
#   dtmpc_web   npm ci (again only when package.json or the lockfile change),
#               then the web build (node build.mjs) into web/dist/; part of ALL.
#   tests       web.unit (node --test, the pure modules) and web.browser (Debian's
#               chromium through playwright-core against a real `dtmpc serve`).
find_program(DTMPC_NODE node)
find_program(DTMPC_NPM npm)
if(NOT DTMPC_NODE OR NOT DTMPC_NPM)
  message(FATAL_ERROR "web/: node and npm not found (the dashboard is built with them): "
                      "run `bash scripts/install-deps.sh`")
endif()
execute_process(COMMAND ${DTMPC_NODE} --version OUTPUT_VARIABLE node_version
                OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX REPLACE "^v([0-9]+).*" "\\1" node_major "${node_version}")
if(node_major LESS 18)
  message(FATAL_ERROR "web/: Node.js ${node_version} is too old (>= 18 needed): "
                      "run `bash scripts/install-deps.sh`")
endif()

set(web_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  COMMAND ${DTMPC_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  DEPENDS ${web_dir}/package.json ${web_dir}/package-lock.json
  WORKING_DIRECTORY ${web_dir}
  COMMENT "web: npm ci (uPlot, playwright-core from the committed lockfile)"
  VERBATIM)
file(GLOB_RECURSE web_sources CONFIGURE_DEPENDS ${web_dir}/src/*)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web-build.stamp
  COMMAND ${DTMPC_NODE} build.mjs
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/web-build.stamp
  DEPENDS ${web_sources} ${web_dir}/build.mjs ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  WORKING_DIRECTORY ${web_dir}
  COMMENT "web: build into web/dist/"
  VERBATIM)
add_custom_target(dtmpc_web ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/web-build.stamp)

if(DTMPC_BUILD_TESTS)
  file(GLOB web_unit_tests CONFIGURE_DEPENDS ${web_dir}/test/unit/*.test.mjs)
  add_test(NAME web.unit COMMAND ${DTMPC_NODE} --test ${web_unit_tests} WORKING_DIRECTORY ${web_dir})
  # Both read the build's sample run log (tests/CMakeLists.txt: dtmpc_sample_run).
  set_tests_properties(web.unit PROPERTIES ENVIRONMENT "DTMPC_SAMPLE_RUN=${DTMPC_SAMPLE_RUN}")
  # One chromium and one `dtmpc serve --port 0` for all browser tests (see the file).
  add_test(NAME web.browser
           COMMAND ${DTMPC_NODE} --test ${web_dir}/test/browser/dashboard.test.mjs
           WORKING_DIRECTORY ${web_dir})
  set_tests_properties(web.browser PROPERTIES TIMEOUT 900
                       ENVIRONMENT "DTMPC_BIN=$<TARGET_FILE:dtmpc>;DTMPC_SAMPLE_RUN=${DTMPC_SAMPLE_RUN}")
endif()

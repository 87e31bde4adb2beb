# Tests of the dashboard server (`dtmpc serve`): each starts the real binary on
# 127.0.0.1 port 0 as a child process, talks HTTP/SSE to it and stops it by pid.
function(dtmpc_server_test name)
  dtmpc_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE PkgConfig::HTTPLIB Threads::Threads)
  target_compile_definitions(${name} PRIVATE DTMPC_BINARY="$<TARGET_FILE:dtmpc>"
                                             DTMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} dtmpc)
endfunction()

dtmpc_server_test(server_security_test server_security_test.cc)
dtmpc_server_test(server_api_test server_api_test.cc)
dtmpc_server_test(server_events_test server_events_test.cc)
dtmpc_server_test(server_shutdown_test server_shutdown_test.cc)
dtmpc_server_test(server_fuzz_findings_test fuzz_findings_test.cc)
dtmpc_server_test(server_slow_clients_test server_slow_clients_test.cc)
# Unit tests of the server's parts (no process).
dtmpc_test(server_parts_test http_security_test.cc sse_broadcaster_test.cc static_files_test.cc)

# The server benchmark (not a test; see the header of server_bench.cc):
#   build/ci/tests/server/server_bench [--trials N] [--json FILE] [--only PART]
add_executable(server_bench server_bench.cc)
target_link_libraries(server_bench PRIVATE dtmpc_server dtmpc_runlog dtmpc_warnings
                                           PkgConfig::HTTPLIB Threads::Threads)
target_include_directories(server_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(server_bench PRIVATE DTMPC_BINARY="$<TARGET_FILE:dtmpc>"
                                                DTMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(server_bench dtmpc)

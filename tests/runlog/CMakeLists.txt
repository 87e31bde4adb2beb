dtmpc_test(runlog_run_log_test run_log_test.cc)

# The run log's JSON Schema (docs/schema/run_log.schema.json) against the output of dtmpc run (the
# build's sample log and a dynamic-model run), dtmpc sim --dds (DDS domain 150, loopback) and
# dtmpc serve's SSE replan events; each also checks that a renamed field is refused.
set(schema ${PROJECT_SOURCE_DIR}/docs/schema/run_log.schema.json)
set(schema_test ${CMAKE_CURRENT_SOURCE_DIR}/run_log_schema_test.py)
add_test(NAME runlog_schema.run
         COMMAND ${DTMPC_PYTHON3} ${schema_test} run $<TARGET_FILE:dtmpc> ${schema}
                 ${CMAKE_CURRENT_BINARY_DIR}/schema ${DTMPC_SAMPLE_RUN})
add_test(NAME runlog_schema.sim_dds
         COMMAND ${DTMPC_PYTHON3} ${schema_test} sim-dds $<TARGET_FILE:dtmpc> ${schema}
                 ${CMAKE_CURRENT_BINARY_DIR}/schema
                 ${PROJECT_SOURCE_DIR}/src/dds/cyclonedds-loopback.xml 150)
add_test(NAME runlog_schema.sse
         COMMAND ${DTMPC_PYTHON3} ${schema_test} sse $<TARGET_FILE:dtmpc> ${schema}
                 ${CMAKE_CURRENT_BINARY_DIR}/schema)
set_tests_properties(runlog_schema.run runlog_schema.sim_dds runlog_schema.sse
                     PROPERTIES TIMEOUT 900)
set_tests_properties(runlog_schema.sim_dds PROPERTIES LABELS dds)

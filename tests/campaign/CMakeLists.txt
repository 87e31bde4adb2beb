# Risk campaigns: statistics, the episode audit, the spec, and the
# dtmpc campaign command end to end (local workers and a real Slurm cluster).
dtmpc_test(campaign_test statistics_test.cc audit_test.cc spec_test.cc worker_pool_test.cc)
target_compile_definitions(campaign_test PRIVATE DTMPC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Runs the dtmpc executable (worker processes, resume, Slurm chunks).
dtmpc_test(campaign_cli_test campaign_cli_test.cc)
target_compile_definitions(campaign_cli_test PRIVATE DTMPC_BINARY="$<TARGET_FILE:dtmpc>")
add_dependencies(campaign_cli_test dtmpc)

# A real one-node Slurm cluster (munged, slurmctld, slurmd) started and stopped
# by the test: --slurm gives the --jobs 2 table; a killed task resumes.
add_test(NAME campaign_slurm_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.sh $<TARGET_FILE:dtmpc>)
set_tests_properties(campaign_slurm_test PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

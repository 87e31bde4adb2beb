# The CLI's own formatting (src/cli is not part of dtmpc_lib): its sources are
# compiled into the test.
dtmpc_test(cli_summary_test summary_test.cc ${PROJECT_SOURCE_DIR}/src/cli/run_options.cc
           ${PROJECT_SOURCE_DIR}/src/cli/args.cc)
target_include_directories(cli_summary_test PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)

# The CLI's own formatting (the library dtmpc_cli of src/cli/; its headers include commonroad/
# and sim/).
dtmpc_test(cli_summary_test summary_test.cc)
target_include_directories(cli_summary_test PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(cli_summary_test PRIVATE dtmpc_commonroad dtmpc_sim)

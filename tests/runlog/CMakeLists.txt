dtmpc_test(runlog_run_log_test run_log_test.cc)

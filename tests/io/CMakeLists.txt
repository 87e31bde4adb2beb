dtmpc_test(io_run_log_test run_log_test.cc atomic_file_test.cc)

# core: the median and percentile of the reports.
dtmpc_test(core_percentile_test percentile_test.cc)

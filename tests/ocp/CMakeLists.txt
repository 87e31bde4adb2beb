dtmpc_test(ocp_ipopt_test ipopt_ocp_test.cc)
